# CTest script: the include-graph test (include_graph_test.cmake) catches
# what it is for. Run on include_graph_fixture/, a tree with a planted
# include up a layer, a public header including an internal one and a folder
# missing from its table, it must fail naming each, and none of the allowed
# includes (down a layer, a unit test's, a folder's own internal header).
#   cmake -DCHECKER=include_graph_test.cmake -DFIXTURE=include_graph_fixture -P include_graph_fixture_test.cmake
cmake_minimum_required(VERSION 3.16)
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${FIXTURE} -P ${CHECKER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the include-graph check passed a tree with planted violations:\n${report}")
endif()
set(expected
  "src/axzb/low/low.cc: includes axzb/high/public.h, a layer above its own"
  "src/axzb/high/public.h: a public header includes the internal axzb/low/internal/detail.h"
  "src/axzb/stray/stray.h: its folder is not in the layer table")
foreach(line IN LISTS expected)
  string(FIND "${report}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the include-graph check did not report \"${line}\":\n${report}")
  endif()
endforeach()
foreach(allowed "low_test.cc" "public.h: includes axzb/low/low.h" "low.cc: includes axzb/low/internal")
  string(FIND "${report}" "${allowed}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the include-graph check reported an allowed include (${allowed}):\n${report}")
  endif()
endforeach()
message(STATUS "the include-graph check reports each planted violation and nothing else")
