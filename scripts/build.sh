#!/usr/bin/env bash
# Installs what is missing, then configures and builds posesynth (Release)
# into ${POSESYNTH_BUILD_DIR:-build}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build_dir="${POSESYNTH_BUILD_DIR:-build}"
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release
cmake --build "${build_dir}" -j "$(nproc)"
