# The libraries, one per group of layers (DEVELOPING.md draws them), and
# the names find_package(axzb) exports them under:
#   axzb             axzb::axzb        core, numerics, model, certify,
#                                      solvers, calibration: the calibration library
#                                      (no file I/O, no processes)
#   axzb_planning    axzb::planning    the station planner, incremental
#                                      calibration, the drift check (pose
#                                      level: no OpenCV, no simulation)
#   axzb_simulation  axzb::simulation  robot kinematics, the paper's
#                                      simulator, outliers
#   axzb_images      axzb::images      images in: targets, detection, camera
#                                      model, refinement on the images, the
#                                      image pipeline (OpenCV)
#   axzb_candidates  axzb::candidates  candidate stations from robots and
#                                      views, the planner run on them
#   axzb_app         axzb::app         the JSON and YAML formats, files,
#                                      images from disk, the paper's
#                                      experiment (study)
# Every .cc of a layer's folder is picked up by a glob; *_test.cc files go
# into the test binary instead (tests/CMakeLists.txt).
function(axzb_layer_sources out)
  set(sources)
  foreach(dir ${ARGN})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
    list(APPEND sources ${found})
  endforeach()
  list(FILTER sources EXCLUDE REGEX "_test\\.cc$")
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

axzb_layer_sources(AXZB_SOURCES core numerics model certify solvers calibration)
add_library(axzb ${AXZB_SOURCES})
add_library(axzb::axzb ALIAS axzb)
target_include_directories(axzb PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(axzb PUBLIC Eigen3::Eigen PRIVATE Ceres::ceres Threads::Threads)
target_compile_features(axzb PUBLIC cxx_std_17)

axzb_layer_sources(AXZB_PLANNING_SOURCES planning)
add_library(axzb_planning ${AXZB_PLANNING_SOURCES})
add_library(axzb::planning ALIAS axzb_planning)
set_target_properties(axzb_planning PROPERTIES EXPORT_NAME planning)
target_link_libraries(axzb_planning PUBLIC axzb)

axzb_layer_sources(AXZB_SIMULATION_SOURCES simulation)
add_library(axzb_simulation ${AXZB_SIMULATION_SOURCES})
add_library(axzb::simulation ALIAS axzb_simulation)
set_target_properties(axzb_simulation PROPERTIES EXPORT_NAME simulation)
target_link_libraries(axzb_simulation PUBLIC axzb)

axzb_layer_sources(AXZB_IMAGES_SOURCES images)
add_library(axzb_images ${AXZB_IMAGES_SOURCES})
add_library(axzb::images ALIAS axzb_images)
set_target_properties(axzb_images PROPERTIES EXPORT_NAME images)
target_include_directories(axzb_images PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(axzb_images PUBLIC axzb axzb_simulation ${AXZB_OPENCV_LIBS} PRIVATE Ceres::ceres Threads::Threads)

axzb_layer_sources(AXZB_CANDIDATES_SOURCES candidates)
add_library(axzb_candidates ${AXZB_CANDIDATES_SOURCES})
add_library(axzb::candidates ALIAS axzb_candidates)
set_target_properties(axzb_candidates PROPERTIES EXPORT_NAME candidates)
target_link_libraries(axzb_candidates PUBLIC axzb axzb_planning axzb_simulation axzb_images)

axzb_layer_sources(AXZB_APP_SOURCES app)
add_library(axzb_app ${AXZB_APP_SOURCES})
add_library(axzb::app ALIAS axzb_app)
set_target_properties(axzb_app PROPERTIES EXPORT_NAME app)
target_link_libraries(axzb_app PUBLIC axzb axzb_planning axzb_simulation axzb_images axzb_candidates
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> yaml-cpp Threads::Threads)

foreach(layer axzb axzb_simulation axzb_images axzb_planning axzb_candidates axzb_app)
  axzb_unity_sources(${layer})
endforeach()
# libFuzzer's coverage instrumentation (sanitizer build only; top level) on
# the layers the harnesses in fuzz/ call: poses and solvers, the readers, and
# the camera and target models the image manifest reader validates.
foreach(layer axzb axzb_images axzb_app)
  target_compile_options(${layer} PRIVATE ${AXZB_FUZZ_COVERAGE})
endforeach()

install(TARGETS axzb axzb_planning axzb_simulation axzb_images axzb_candidates axzb_app EXPORT axzbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Only the public headers are installed: every folder but numerics/ and
# anything under an internal/ folder (tests/install_headers_test.cmake
# compiles each installed header on its own).
file(GLOB_RECURSE AXZB_HEADERS CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.h)
foreach(header ${AXZB_HEADERS})
  if(header MATCHES "(^|/)internal/" OR header MATCHES "^numerics/")
    continue()
  endif()
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/axzb/${dir})
endforeach()
