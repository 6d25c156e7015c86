#!/usr/bin/env bash
# Installs the Debian packages axzb needs (only those missing), then
# configures and builds it in ./build: Release, clang, Ninja, unity batches
# (cmake/AxzbBuild.cmake). Safe to run again. clang compiles the tree with
# 0.6x the CPU time of g++ at the same speed of the code (DEVELOPING.md,
# "Build"); CC=gcc CXX=g++ scripts/setup.sh builds a new ./build with g++.
# Usage: scripts/setup.sh          everything: library, CLI, tests, benchmarks,
#                                  Python package (and clang's sanitizer runtimes for build-san)
#        scripts/setup.sh --demo   only what `build/axzb demo` needs: the
#                                  libraries and the CLI (scripts/run.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}

# The library and the CLI.
packages=(build-essential clang cmake ninja-build libeigen3-dev libceres-dev libopencv-dev libopencv-contrib-dev
          libyaml-cpp-dev nlohmann-json3-dev libcli11-dev)
if [ "$mode" != "--demo" ]; then
  # The tests, the benchmarks, the Python package; clang's sanitizer
  # runtimes for the sanitizer and fuzzing build; universal-ctags for the test Build.UnityNames;
  # coinor-csdp: the tests' reference SDP solver (certify/).
  packages+=(libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib
             pybind11-dev python3-dev python3-numpy python3-pytest python3-opencv python3-venv
             libclang-rt-14-dev universal-ctags coinor-csdp)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

options=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON)
# A new build folder uses Ninja; one made before keeps its generator.
[ -f build/CMakeCache.txt ] || options+=(-G Ninja)
targets=()
if [ "$mode" = "--demo" ]; then
  targets=(--target axzb_cli)
  # A new build folder for the demo alone needs neither GoogleTest nor Google
  # Benchmark (the Python package is built only if pybind11 is there).
  [ -f build/CMakeCache.txt ] || options+=(-DAXZB_BUILD_TESTS=OFF -DAXZB_BUILD_BENCHMARKS=OFF)
else
  # The test binaries at -O0, the libraries they test at the build type's
  # -O3 (cmake/AxzbBuild.cmake).
  options+=(-DAXZB_BUILD_TESTS=ON -DAXZB_BUILD_BENCHMARKS=ON -DAXZB_TEST_CXX_FLAGS=-O0)
fi
CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S . -B build "${options[@]}" >/dev/null
cmake --build build -j"$(nproc)" "${targets[@]}"
