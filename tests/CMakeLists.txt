# One test binary for the library (unit tests beside the code in src/axzb and
# cross-cutting suites here), one for the command line. Their tests are
# registered with CTest in batches of one suite (cmake/AxzbTests.cmake): a
# failing batch's output names the failing test; to run one test alone,
# `build/tests/axzb_tests --gtest_filter=Suite.Name`. ml's 1200-trial
# efficiency test runs alone, so that scripts/test.sh can leave it out of
# the sanitizer suite.
file(GLOB_RECURSE AXZB_UNIT_TESTS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/axzb/*_test.cc)
file(GLOB AXZB_SUITE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER AXZB_SUITE_TESTS EXCLUDE REGEX "cli_test\\.cc$")

add_executable(axzb_tests ${AXZB_UNIT_TESTS} ${AXZB_SUITE_TESTS})
target_include_directories(axzb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(axzb_tests PRIVATE axzb axzb_planning axzb_simulation axzb_images axzb_candidates axzb_app GTest::gtest GTest::gmock GTest::gtest_main
  nlohmann_json::nlohmann_json)
if(AXZB_WITH_OPENCV)
  target_link_libraries(axzb_tests PRIVATE axzb_opencv_reference)
  target_compile_definitions(axzb_tests PRIVATE AXZB_WITH_OPENCV=1)
endif()
target_compile_definitions(axzb_tests PRIVATE AXZB_SHARED_DATA_DIR="${AXZB_SHARED_DATA_DIR}")
# The sanitizer build: property tests draw fewer problems (test_util.h).
if(AXZB_SANITIZE OR AXZB_BUILD_FUZZERS)
  target_compile_definitions(axzb_tests PRIVATE AXZB_SANITIZED_BUILD=1)
endif()
# Their many image helpers (Render, Chessboard, Charuco, Realistic, ...)
# share names with other image tests': each is compiled on its own.
axzb_no_unity(${PROJECT_SOURCE_DIR}/src/axzb/images/detect_test.cc
              ${PROJECT_SOURCE_DIR}/src/axzb/images/pipeline_test.cc)
axzb_unity_sources(axzb_tests)
target_compile_options(axzb_tests PRIVATE ${AXZB_TEST_CXX_FLAGS_LIST})
axzb_link_library_code_first(axzb_tests "${AXZB_TEST_CXX_FLAGS}" axzb axzb_planning axzb_simulation axzb_images axzb_candidates axzb_app)
axzb_add_gtest_batches(axzb_tests SOLO "^Ml\\.IsEfficientToWithinFourPercent$")

add_executable(axzb_cli_tests cli_test.cc)
target_link_libraries(axzb_cli_tests PRIVATE axzb axzb_simulation axzb_app GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_definitions(axzb_cli_tests PRIVATE
  AXZB_CLI_PATH="$<TARGET_FILE:axzb_cli>"
  AXZB_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(axzb_cli_tests axzb_cli)
axzb_unity_sources(axzb_cli_tests)
target_compile_options(axzb_cli_tests PRIVATE ${AXZB_TEST_CXX_FLAGS_LIST})
axzb_link_library_code_first(axzb_cli_tests "${AXZB_TEST_CXX_FLAGS}" axzb axzb_simulation axzb_app)
axzb_add_gtest_batches(axzb_cli_tests)

# The compiler of the two install tests: g++ where the tree is built with
# another (scripts/setup.sh builds with clang), as a Debian user's own project
# would be by default, so that the public headers and the installed package
# are checked with both compilers.
find_program(AXZB_CONSUMER_CXX NAMES g++ c++ DOC "Compiler of the install tests' outside project")
if(NOT AXZB_CONSUMER_CXX)
  set(AXZB_CONSUMER_CXX ${CMAKE_CXX_COMPILER})
endif()

# The install prefix holds only public headers, and each compiles alone.
# The image pipeline's headers and the app layer's image files use OpenCV
# types (cv::Mat): OpenCV's include directories join Eigen's for them (a
# list, passed with '|' for ';'), and for them only.
get_target_property(AXZB_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
string(REPLACE ";" "|" AXZB_OPENCV_INCLUDE "${OpenCV_INCLUDE_DIRS}")
add_test(NAME Install.PublicHeadersCompileAlone
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_headers_prefix
          -DCXX=${AXZB_CONSUMER_CXX} -DEIGEN_INCLUDE=${AXZB_EIGEN_INCLUDE}
          "-DOPENCV_INCLUDE=${AXZB_OPENCV_INCLUDE}"
          "-DOPENCV_HEADERS=axzb/images/|axzb/app/image_files.h|axzb/app/image_calibration_json.h|axzb/app/image_report.h"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_headers_test.cmake)

# The include graph against the layer table of DEVELOPING.md (its single
# source), and that check run on a tree with planted violations, which it
# must report.
add_test(NAME Layers.IncludeGraph
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.cmake)
add_test(NAME Layers.IncludeGraphCatchesViolations
  COMMAND ${CMAKE_COMMAND} -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.cmake
          -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/include_graph_fixture
          -P ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_fixture_test.cmake)

# The README's library snippet (its CMakeLists.txt and sources), configured,
# built and run against the installed package.
add_test(NAME Install.ReadmeConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/readme_consumer -DCXX=${AXZB_CONSUMER_CXX}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_consumer_test.cmake)
set_tests_properties(Install.ReadmeConsumer PROPERTIES TIMEOUT 900)
