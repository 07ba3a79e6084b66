#!/usr/bin/env bash
# The test suite: installs what is missing, builds (Release, -Werror) and runs
# every GoogleTest with ctest. Benchmarks are built, not run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir="${POSESYNTH_BUILD_DIR:-build}"
# llvmpipe renders on the calling thread: tests run two at a time instead.
export LP_NUM_THREADS=0
ctest --test-dir "${build_dir}" --output-on-failure -j "$(nproc)" --timeout 600
