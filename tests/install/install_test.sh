#!/usr/bin/env bash
# Installs the built posesynth into a temporary prefix, then configures, builds
# and runs a separate project that finds it with find_package(posesynth).
set -euo pipefail
build_dir="$1"
source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
cmake --install "${build_dir}" --prefix "${work}/prefix" >/dev/null
cmake -S "${source_dir}/tests/install/consumer" -B "${work}/consumer" \
  -DCMAKE_PREFIX_PATH="${work}/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "${work}/consumer" >/dev/null
"${work}/consumer/consumer"
