cmake_minimum_required(VERSION 3.16)
project(axzb VERSION 0.1.0 LANGUAGES CXX)

# Simultaneous robot-world and hand-eye calibration, A_i X = Z B_i.
# Dependencies come from Debian packages (see scripts/setup.sh).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AXZB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AXZB_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(AXZB_WITH_OPENCV "Compare against OpenCV in tests and benchmarks" ON)
# The Python package (python/, docs/python.md): on when pybind11 and numpy
# are found for Debian's /usr/bin/python3 (Python_EXECUTABLE to use another).
set(AXZB_BUILD_PYTHON "AUTO" CACHE STRING "Build the Python package: ON, OFF or AUTO (if pybind11 and numpy are found)")
# The real image data set of the tests (data/charuco_eye_to_hand in it).
get_filename_component(_axzb_shared_data "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(AXZB_SHARED_DATA_DIR "${_axzb_shared_data}" CACHE PATH "Folder holding the shared test data sets")
# Sanitizer and fuzzing builds (docs/fuzzing.md), each in its own build dir.
set(AXZB_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(AXZB_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AxzbBuild)  # unity batches, the sanitizer build's test flags

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)
# The image pipeline (src/axzb/images): OpenCV with contrib's aruco (ChArUco).
set(AXZB_OPENCV_LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(yaml-cpp REQUIRED)

add_compile_options(-Wall -Wextra)
if(AXZB_SANITIZE)
  add_compile_options(-fsanitize=${AXZB_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${AXZB_SANITIZE})
endif()
if(AXZB_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AXZB_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Sanitizers everywhere; libFuzzer's coverage instrumentation only where the
  # harnesses run (the layers they call, src/axzb/CMakeLists.txt, and fuzz/,
  # which links libFuzzer): the tests and the CLI are not fuzzed, and compile
  # faster without it. UBSan runs every check of -fsanitize=undefined except
  # four whose instrumentation of each memory access made the libraries'
  # compile take 1.7x as long (docs/fuzzing.md): null and object-size (a bad
  # access through such a pointer is an ASan report), alignment and
  # pointer-overflow.
  add_compile_options(-fsanitize=address,undefined
                      -fno-sanitize=alignment,null,pointer-overflow,object-size
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  set(AXZB_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src/axzb)
add_subdirectory(tools)

if(NOT AXZB_BUILD_PYTHON STREQUAL "OFF")
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND Python_NumPy_FOUND AND pybind11_FOUND)
    set(AXZB_PYTHON_ENABLED ON)
  elseif(AXZB_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "AXZB_BUILD_PYTHON=ON needs pybind11 and numpy for ${Python_EXECUTABLE}")
  else()
    message(STATUS "axzb: the Python package is not built (pybind11 or numpy not found)")
  endif()
endif()

if(AXZB_WITH_OPENCV AND (AXZB_BUILD_TESTS OR AXZB_BUILD_BENCHMARKS))
  add_subdirectory(reference)
endif()

if(AXZB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(AxzbTests)  # axzb_add_gtest_batches
  add_subdirectory(tests)
endif()

if(AXZB_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

if(AXZB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(AXZB_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Build.UnityNames: no two .cc files of a target define the same file-local
# name, so that any of them can share a unity batch (cmake/AxzbBuild.cmake).
if(AXZB_BUILD_TESTS)
  find_program(AXZB_CTAGS ctags)
  find_program(AXZB_PYTHON3 python3)
  get_property(AXZB_UNITY_LISTS GLOBAL PROPERTY AXZB_UNITY_SOURCE_LISTS)
  if(AXZB_CTAGS AND AXZB_PYTHON3)
    add_test(NAME Build.UnityNames
      COMMAND ${AXZB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/unity_names.py ${AXZB_UNITY_LISTS})
    set_tests_properties(Build.UnityNames PROPERTIES ENVIRONMENT "AXZB_CTAGS=${AXZB_CTAGS}")
  else()
    message(STATUS "axzb: Build.UnityNames needs universal-ctags and python3 (scripts/setup.sh installs them)")
  endif()
endif()

# Package config so that find_package(axzb) works after cmake --install.
include(CMakePackageConfigHelpers)
install(EXPORT axzbTargets NAMESPACE axzb:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/axzb)
configure_package_config_file(cmake/axzbConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/axzbConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/axzb)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/axzbConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/axzbConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/axzbConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/axzb)
