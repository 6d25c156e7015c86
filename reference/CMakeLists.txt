# OpenCV's calibrateRobotWorldHandEye behind our types: the peer that tests
# compare against and benchmarks time. Not part of the installed library.
add_library(axzb_opencv_reference STATIC opencv_reference.cc opencv_image_pipeline.cc)
target_include_directories(axzb_opencv_reference PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(axzb_opencv_reference PUBLIC axzb axzb_images PRIVATE opencv_core opencv_calib3d)
axzb_unity_sources(axzb_opencv_reference)
