#!/usr/bin/env bash
# Configures and builds ./build-san: clang, AddressSanitizer +
# UndefinedBehaviorSanitizer on every target (the checks CMakeLists.txt
# lists), libFuzzer coverage instrumentation on the layers the harnesses
# call and on the harnesses, -O1 with line tables
# (the tests and the CLI -O0: half the compile time; docs/fuzzing.md); Ninja and unity batches as ./build (scripts/setup.sh).
# It holds the test suite and the fuzz harnesses, so that CI compiles the
# tree twice in all (./build and this), not three times. Needs clang
# (scripts/setup.sh).
# Usage: scripts/build_sanitized.sh [TARGET...]   (default: everything)
set -euo pipefail
cd "$(dirname "$0")/.."
options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON)
# A new build folder uses Ninja; one made before keeps its generator.
[ -f build-san/CMakeCache.txt ] || options+=(-G Ninja)
CC=clang CXX=clang++ cmake -S . -B build-san "${options[@]}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DAXZB_TEST_CXX_FLAGS=-O0 -DAXZB_CLI_CXX_FLAGS=-O0 \
  -DAXZB_BUILD_FUZZERS=ON -DAXZB_BUILD_BENCHMARKS=OFF -DAXZB_BUILD_PYTHON=OFF >/dev/null
if [ $# -gt 0 ]; then
  cmake --build build-san -j"$(nproc)" --target "$@"
else
  cmake --build build-san -j"$(nproc)"
fi
