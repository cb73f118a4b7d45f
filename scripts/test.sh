#!/usr/bin/env bash
# The test command: set-up, configure, build (Release, all cores), run every test of every tier
# (tests/README.md; `ctest -L unit` etc. in build/ runs one tier).
# Non-zero on any failure.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
cd build
ctest --output-on-failure -j "$jobs" --timeout 600
