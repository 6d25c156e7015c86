# libFuzzer harnesses (docs/fuzzing.md). The top-level AXZB_BUILD_FUZZERS
# compiles everything with ASan/UBSan, the libraries and these with
# libFuzzer's coverage instrumentation; these link libFuzzer.
foreach(harness parse_fuzzer calibrate_fuzzer dataset_fuzzer)
  add_executable(${harness} ${harness}.cc)
  target_link_libraries(${harness} PRIVATE axzb axzb_app)
  target_compile_options(${harness} PRIVATE ${AXZB_FUZZ_COVERAGE})
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
