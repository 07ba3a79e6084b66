#!/usr/bin/env bash
# The test suite: installs what is missing, builds (Release, -Werror) and runs
# every GoogleTest with ctest. Benchmarks are built, not run. A skipped test
# (GTEST_SKIP, or a failed SetUpTestSuite, which GoogleTest reports as
# skipped) fails the suite: nothing untested counts as passing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir="${POSESYNTH_BUILD_DIR:-build}"
# llvmpipe renders on the calling thread: tests run two at a time instead.
export LP_NUM_THREADS=0
# libgomp's threads sleep instead of spinning between torch's parallel
# regions: on cores shared with other processes (tests run two at a time)
# spinning made two torch threads 5x slower than one (docs/performance.md).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
log="${build_dir}/ctest_output.txt"
status=0
ctest --test-dir "${build_dir}" --output-on-failure -j "$(nproc)" --timeout 600 \
  | tee "${log}" || status=$?
if grep -q "(Skipped)" "${log}"; then
  echo "test.sh: these tests were skipped, which counts as a failure:"
  grep "(Skipped)" "${log}"
  exit 1
fi
exit "${status}"
