# axzb_add_gtest_batches(target [BATCH_SIZE n] [SOLO regex])
# Registers the tests of a GoogleTest executable with CTest in batches
# (cmake/gtest_batches.cmake): up to BATCH_SIZE tests of one suite per
# process, so that the suite does not start the binary (and load OpenCV,
# Ceres, the sanitizer runtime) once per test. The list is read from the
# binary after each build, as gtest_discover_tests does; a test matching SOLO
# runs alone under its full name.
set(AXZB_GTEST_BATCHES_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/gtest_batches.cmake)

function(axzb_add_gtest_batches target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "BATCH_SIZE;SOLO" "")
  if(NOT arg_BATCH_SIZE)
    set(arg_BATCH_SIZE 8)
  endif()
  set(ctest_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_batches.cmake)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DTEST_EXECUTABLE=$<TARGET_FILE:${target}>
            -DCTEST_FILE=${ctest_file} -DBATCH_SIZE=${arg_BATCH_SIZE}
            "-DSOLO=${arg_SOLO}"
            -P ${AXZB_GTEST_BATCHES_SCRIPT}
    BYPRODUCTS ${ctest_file}
    VERBATIM)
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake)
  file(WRITE ${include_file}
    "if(EXISTS \"${ctest_file}\")\n"
    "  include(\"${ctest_file}\")\n"
    "else()\n"
    "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()
