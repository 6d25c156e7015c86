#!/usr/bin/env bash
# Builds the fuzz harnesses in ./build-san (scripts/build_sanitized.sh: clang,
# ASan+UBSan, libFuzzer) and runs each for SECONDS (default 25) on one core
# from the committed seed corpus. New inputs go to build-san/corpus/<harness>/,
# crashes, hangs and sanitizer reports to build-san/artifacts/ and make this
# script fail.
# Usage: fuzz/run.sh [SECONDS] [HARNESS...]   (see docs/fuzzing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-25}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(parse_fuzzer calibrate_fuzzer dataset_fuzzer)

scripts/build_sanitized.sh "${harnesses[@]}"

mkdir -p build-san/artifacts
for h in "${harnesses[@]}"; do
  mkdir -p "build-san/corpus/$h"
  echo "fuzz: $h for ${seconds}s" >&2
  # -timeout: one input taking longer is a hang; -max_len fits the seeds.
  "build-san/fuzz/$h" -max_total_time="$seconds" -timeout=10 -max_len=16384 \
    -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-san/artifacts/$h-" \
    "build-san/corpus/$h" "fuzz/corpus/$h"
done
