#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build what the demo needs
# (the libraries and the CLI; scripts/test.sh builds the rest), and run the
# main job on a built-in default: simulate the paper's PUMA 560 setup,
# calibrate it, print X, Z and the errors against the truth.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --demo
build/axzb demo "$@"
