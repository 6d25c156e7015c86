# libFuzzer harnesses (docs/fuzzing.md). The top-level AXZB_BUILD_FUZZERS
# compiles everything with coverage and ASan/UBSan; these link libFuzzer.
foreach(harness parse_fuzzer calibrate_fuzzer dataset_fuzzer)
  add_executable(${harness} ${harness}.cc)
  target_link_libraries(${harness} PRIVATE axzb axzb_app)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
