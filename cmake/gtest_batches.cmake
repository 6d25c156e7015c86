# Build-time script of axzb_add_gtest_batches (AxzbTests.cmake): lists the
# tests of a GoogleTest binary and writes the CTest file that registers them
# in batches, one process per batch instead of one per test.
#   cmake -DTEST_EXECUTABLE=... -DCTEST_FILE=... -DBATCH_SIZE=N
#         [-DSOLO=regex] -P gtest_batches.cmake
# A batch holds up to BATCH_SIZE consecutive tests of one test suite and is
# named after the suite: `Suite` when one batch holds the whole suite (filter
# `Suite.*`), else `Suite/1`, `Suite/2`, ... (filter `Suite.A:Suite.B:...`).
# A test whose full name matches SOLO is registered alone under that name,
# so that `ctest -R` / `-E` can select it.
cmake_minimum_required(VERSION 3.16)
execute_process(COMMAND ${TEST_EXECUTABLE} --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors
                RESULT_VARIABLE rc TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${rc}): ${errors}")
endif()
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")

set(suites "")
set(suite "")
foreach(line IN LISTS lines)
  # "Suite." or "  Test", each maybe followed by "  # TypeParam = ..." or
  # "  # GetParam() = ...".
  string(REGEX REPLACE "#.*" "" line "${line}")
  if(line MATCHES "^[ ]+([^ ]+)")
    set(name "${CMAKE_MATCH_1}")
    if(suite STREQUAL "" OR name MATCHES "^DISABLED_" OR suite MATCHES "^DISABLED_|/DISABLED_")
      continue()
    endif()
    list(APPEND tests_of_${suite} "${name}")
  elseif(line MATCHES "^([^ ]+)\\.[ ]*$")
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
  endif()
endforeach()

set(script "# Written by cmake/gtest_batches.cmake from ${TEST_EXECUTABLE}\n")
function(add_batch name filter)
  string(APPEND script "add_test(\"${name}\" \"${TEST_EXECUTABLE}\" \"--gtest_filter=${filter}\")\n")
  set(script "${script}" PARENT_SCOPE)
endfunction()

foreach(suite IN LISTS suites)
  set(batched "")
  foreach(name IN LISTS tests_of_${suite})
    if(SOLO AND "${suite}.${name}" MATCHES "${SOLO}")
      add_batch("${suite}.${name}" "${suite}.${name}")
    else()
      list(APPEND batched "${name}")
    endif()
  endforeach()
  list(LENGTH batched n)
  if(n EQUAL 0)
    continue()
  endif()
  list(LENGTH tests_of_${suite} all)
  if(n LESS_EQUAL BATCH_SIZE AND n EQUAL all)
    add_batch("${suite}" "${suite}.*")
    continue()
  endif()
  set(index 0)
  set(part 1)
  while(index LESS n)
    set(filter "")
    set(k 0)
    while(k LESS BATCH_SIZE AND index LESS n)
      list(GET batched ${index} name)
      if(filter)
        string(APPEND filter ":")
      endif()
      string(APPEND filter "${suite}.${name}")
      math(EXPR k "${k} + 1")
      math(EXPR index "${index} + 1")
    endwhile()
    add_batch("${suite}/${part}" "${filter}")
    math(EXPR part "${part} + 1")
  endwhile()
endforeach()
file(WRITE "${CTEST_FILE}" "${script}")
