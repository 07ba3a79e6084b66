#!/usr/bin/env bash
# Installs every Debian 12 package posesynth needs to build, test and run.
# Non-interactive; installs only what is missing; uses sudo when not root.
#   scripts/install_deps.sh               what the build, tests and demo need
#   scripts/install_deps.sh --sanitizers  also clang, libFuzzer and the
#                                         sanitizer runtimes (scripts/fuzz.sh,
#                                         scripts/sanitize.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev libceres-dev libopencv-dev
  libosmesa6-dev libgl-dev libassimp-dev
  libgflags-dev libgoogle-glog-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev nlohmann-json3-dev libnanoflann-dev libmeshoptimizer-dev
  zlib1g-dev
  # Photographs for the generator's transfer settings (configs/transfer.flags).
  mate-backgrounds mypaint-data-extras
)
if [ "${1:-}" = "--sanitizers" ]; then
  # clang-14 with libclang_rt (libFuzzer, ASan, UBSan, TSan),
  # llvm-symbolizer for the sanitizers' stack traces, and LLVM's OpenMP with
  # its Archer tool (libarcher.so: libomp's barriers seen by TSan).
  packages+=(clang libclang-rt-dev llvm libomp-dev)
elif [ $# -gt 0 ]; then
  echo "usage: scripts/install_deps.sh [--sanitizers]" >&2
  exit 2
fi

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "${package}" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("${package}")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages are installed."
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
${sudo} apt-get update -qq
${sudo} apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done."
