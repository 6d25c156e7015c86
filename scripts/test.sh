#!/usr/bin/env bash
# Quick start, step 2: install what is missing, build, run the whole test
# suite; then the same suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (./build-san, clang), then a short fuzzing smoke run of the harnesses built
# there. Fails at the first step that fails. See docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

# 1. The normal (Release) build and suite.
scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$jobs"

# 2. The suite under ASan + UBSan: the first report fails its test. Two
# tests run in step 1 alone: the install test only runs the compiler on the
# public headers (no code of ours executes), and ml's 1200-trial efficiency
# test measures a statistic over code paths the other ml tests run here.
scripts/build_sanitized.sh
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
  ctest --test-dir build-san --output-on-failure -j"$jobs" -E '^(Install\..*|Ml\.IsEfficientToWithinFourPercent)$'

# 3. Fuzzing smoke run: the three harnesses at once, 25 s each from the
# committed corpus: on two cores about the executions of 16 s each one
# after another (docs/fuzzing.md).
FUZZ_JOBS=${FUZZ_JOBS:-3} fuzz/run.sh 25
