# Benchmarks measure; tests assert. Run: build/bench/axzb_benchmarks
add_executable(axzb_benchmarks solvers_benchmark.cc)
target_link_libraries(axzb_benchmarks PRIVATE axzb axzb_simulation benchmark::benchmark)
if(AXZB_WITH_OPENCV)
  target_link_libraries(axzb_benchmarks PRIVATE axzb_opencv_reference)
  target_compile_definitions(axzb_benchmarks PRIVATE AXZB_WITH_OPENCV=1)
endif()
add_executable(axzb_mpso_benchmark mpso_benchmark.cc)
target_link_libraries(axzb_mpso_benchmark PRIVATE axzb axzb_simulation)
add_executable(axzb_robust_benchmark robust_benchmark.cc)
target_link_libraries(axzb_robust_benchmark PRIVATE axzb axzb_simulation)
add_executable(axzb_refine_benchmark refine_benchmark.cc)
target_link_libraries(axzb_refine_benchmark PRIVATE axzb axzb_images)
# The detectors on rendered images: detection rate, corner error, time.
add_executable(axzb_detector_benchmark detector_benchmark.cc)
target_link_libraries(axzb_detector_benchmark PRIVATE axzb axzb_images)
# The image pipeline against the truth, OpenCV's pipeline and its own start.
if(AXZB_WITH_OPENCV)
  add_executable(axzb_image_pipeline_benchmark image_pipeline_benchmark.cc)
  target_link_libraries(axzb_image_pipeline_benchmark PRIVATE axzb axzb_images axzb_app
    axzb_opencv_reference)
  target_compile_definitions(axzb_image_pipeline_benchmark PRIVATE AXZB_SHARED_DATA_DIR="${AXZB_SHARED_DATA_DIR}")
endif()
# The station planner against random sets and plain greedy; the drift check's
# detection and false-alarm rates (docs/plan_check.md).
add_executable(axzb_plan_benchmark plan_benchmark.cc)
target_link_libraries(axzb_plan_benchmark PRIVATE axzb axzb_simulation axzb_planning axzb_candidates)
add_executable(axzb_check_benchmark check_benchmark.cc)
target_link_libraries(axzb_check_benchmark PRIVATE axzb axzb_simulation axzb_planning axzb_candidates)
# The certificate of global optimality: fast and slow path times, the
# fraction of hard instances each certifies, ml from the certified start.
add_executable(axzb_certify_benchmark certify_benchmark.cc)
target_link_libraries(axzb_certify_benchmark PRIVATE axzb axzb_simulation)
# Several cameras and targets: the joint ml against each pair alone, its
# consistency, and the time of a large cell.
add_executable(axzb_labelled_benchmark labelled_benchmark.cc)
target_link_libraries(axzb_labelled_benchmark PRIVATE axzb axzb_simulation)
