#!/usr/bin/env bash
# Installs the Debian packages axzb needs (only those missing), then
# configures and builds it in ./build. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake libeigen3-dev libceres-dev libopencv-dev libopencv-contrib-dev libyaml-cpp-dev
          nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev
          libbenchmark-dev python3-matplotlib coinor-csdp
          pybind11-dev python3-dev python3-numpy python3-pytest python3-opencv python3-venv
          clang libclang-rt-14-dev)  # clang: the fuzzing build; coinor-csdp: the tests' reference SDP solver (certify/)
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

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
