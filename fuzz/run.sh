#!/usr/bin/env bash
# Builds the fuzz harnesses in ./build-san (scripts/build_sanitized.sh: clang,
# ASan+UBSan, libFuzzer) and runs each for SECONDS (default 25) from the
# committed seed corpus, FUZZ_JOBS of them at once (default 1: one after
# another; each harness is one process on one core). New inputs go to
# build-san/corpus/<harness>/, crashes, hangs and sanitizer reports to
# build-san/artifacts/ and make this script fail.
# Usage: [FUZZ_JOBS=N] fuzz/run.sh [SECONDS] [HARNESS...]   (see docs/fuzzing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-25}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(parse_fuzzer calibrate_fuzzer dataset_fuzzer)
jobs=${FUZZ_JOBS:-1}

scripts/build_sanitized.sh "${harnesses[@]}"

mkdir -p build-san/artifacts
fuzz_one() {
  local h=$1
  mkdir -p "build-san/corpus/$h"
  # -timeout: one input taking longer is a hang; -max_len fits the seeds.
  "build-san/fuzz/$h" -max_total_time="$seconds" -timeout=10 -max_len=16384 \
    -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-san/artifacts/$h-" \
    "build-san/corpus/$h" "fuzz/corpus/$h"
}
if [ "$jobs" -le 1 ]; then
  for h in "${harnesses[@]}"; do
    echo "fuzz: $h for ${seconds}s" >&2
    fuzz_one "$h"
  done
  exit 0
fi

# Several at once: each harness's output goes to build-san/fuzz-<harness>.log,
# printed when it ends; the script fails if any harness failed.
pids=() names=() failed=0
wait_one() {
  local i=$1
  if wait "${pids[$i]}"; then
    echo "fuzz: ${names[$i]} passed" >&2
  else
    echo "fuzz: ${names[$i]} FAILED" >&2
    failed=1
  fi
  cat "build-san/fuzz-${names[$i]}.log" >&2
}
next=0
for h in "${harnesses[@]}"; do
  if [ $((${#pids[@]} - next)) -ge "$jobs" ]; then
    wait_one "$next"
    next=$((next + 1))
  fi
  echo "fuzz: $h for ${seconds}s" >&2
  fuzz_one "$h" >"build-san/fuzz-$h.log" 2>&1 &
  pids+=($!) names+=("$h")
done
while [ "$next" -lt ${#pids[@]} ]; do
  wait_one "$next"
  next=$((next + 1))
done
exit "$failed"
