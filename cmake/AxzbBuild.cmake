# How the tree is compiled quickly (scripts/setup.sh and
# scripts/build_sanitized.sh turn these on; a plain `cmake -S . -B b` builds
# every .cc on its own, as before):
#
# - Unity build: -DCMAKE_UNITY_BUILD=ON compiles the .cc files of each target
#   in batches of AXZB_UNITY_BATCH_SIZE, one translation unit per batch, so
#   that Eigen, Ceres, OpenCV, CLI11, nlohmann-json and GoogleTest are parsed
#   once per batch instead of once per file. The rule it needs of every .cc
#   file: a name with internal linkage (in an anonymous namespace, or
#   `static` at namespace scope: a helper function, a constant, a struct, a
#   type alias to another type) or a macro must not be defined by a second
#   .cc of the same target, nor repeat a name that a project header declares
#   in the same namespace (render.cc's own kPi was ambiguous with axzb::kPi
#   of core/so3.h, which another file of its batch includes). Give such a
#   helper a name of its own file (e.g. PnPFailure, not Failure). The test Build.UnityNames
#   (cmake/unity_names.py, universal-ctags) checks every pair of files of
#   every target, whichever batch they fall in; a file that cannot follow the
#   rule is kept out with axzb_no_unity(file...).
# - AXZB_TEST_CXX_FLAGS: compile flags for the test binaries only, after
#   the build type's; AXZB_CLI_CXX_FLAGS the same for the CLI. The code they
#   test (the libraries) keeps the build type's flags. scripts/setup.sh
#   passes -O0 for the tests (their batches took 0.4x the CPU time of -O3),
#   scripts/build_sanitized.sh -O0 for both (under ASan + UBSan at -O1 the
#   test files took twice the compile time of -O0).

set(AXZB_UNITY_BATCH_SIZE 8 CACHE STRING "Source files per unity translation unit (CMAKE_UNITY_BUILD=ON)")
set(CMAKE_UNITY_BUILD_BATCH_SIZE ${AXZB_UNITY_BATCH_SIZE})
set(AXZB_TEST_CXX_FLAGS "" CACHE STRING "Compile flags for the test binaries only (e.g. -O0)")
separate_arguments(AXZB_TEST_CXX_FLAGS_LIST UNIX_COMMAND "${AXZB_TEST_CXX_FLAGS}")
set(AXZB_CLI_CXX_FLAGS "" CACHE STRING "Compile flags for the CLI only (e.g. -O0)")
separate_arguments(AXZB_CLI_CXX_FLAGS_LIST UNIX_COMMAND "${AXZB_CLI_CXX_FLAGS}")

# Keeps the given source files (of the calling directory) out of unity batches.
function(axzb_no_unity)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

# Records the .cc files of `target` that a unity build batches together
# (every one not kept out with axzb_no_unity), for Build.UnityNames. Call it
# in the directory that defines the target, after axzb_no_unity.
function(axzb_unity_sources target)
  get_target_property(sources ${target} SOURCES)
  set(listed "")
  foreach(source ${sources})
    if(NOT source MATCHES "\\.cc$")
      continue()
    endif()
    get_source_file_property(skip ${source} SKIP_UNITY_BUILD_INCLUSION)
    if(skip)
      continue()
    endif()
    get_filename_component(path ${source} ABSOLUTE)
    string(APPEND listed "${path}\n")
  endforeach()
  set(list_file ${PROJECT_BINARY_DIR}/unity_sources/${target}.txt)
  file(WRITE ${list_file} "${listed}")
  set_property(GLOBAL APPEND PROPERTY AXZB_UNITY_SOURCE_LISTS ${list_file})
endfunction()

# axzb_link_library_code_first(target flags lib...): where the target's own
# code is compiled with other flags than the libraries' (`flags`, the
# target's AXZB_TEST_CXX_FLAGS or AXZB_CLI_CXX_FLAGS, e.g. -O0), loads every
# member of the given project libraries before the target's objects
# (--whole-archive, in the link options, which come first on the link line).
# An Eigen or Ceres template that both instantiate (JacobiSVD::compute, a
# product kernel) is then kept in the libraries' optimized copy: the linker
# keeps the first copy it meets, and with the objects first that was the
# -O0 one, which made the library code it called run at -O0 (the sanitizer
# suite's heaviest tests took twice as long). With `flags` empty, nothing
# changes.
function(axzb_link_library_code_first target flags)
  if(NOT flags)
    return()
  endif()
  set(files "")
  foreach(lib ${ARGN})
    list(APPEND files "$<TARGET_FILE:${lib}>")
  endforeach()
  target_link_options(${target} PRIVATE "LINKER:--whole-archive" ${files} "LINKER:--no-whole-archive")
endfunction()
