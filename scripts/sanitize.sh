#!/usr/bin/env bash
# The test suite under the sanitizers, built with clang (RelWithDebInfo at
# -O1 with assertions on, -fno-omit-frame-pointer) in its own directory:
#   scripts/sanitize.sh         AddressSanitizer + UndefinedBehaviorSanitizer
#                               in build-asan/: the core, io, eval and forest
#                               tests
#   scripts/sanitize.sh thread  ThreadSanitizer in build-tsan/: the tests of
#                               the threaded parts (renderers in threads,
#                               forest training, the programs' --threads,
#                               the generator's and the dataset's threads)
# A sanitizer report fails the test it occurs in.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-address}"
bash scripts/install_deps.sh --sanitizers
jobs="${POSESYNTH_JOBS:-$(nproc)}"

case "${mode}" in
  address)
    build_dir="${POSESYNTH_ASAN_BUILD_DIR:-build-asan}"
    sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
    targets=(posesynth_core_tests posesynth_io_tests posesynth_eval_tests
             posesynth_forest_tests app_posesynth_eval)
    select=(-L "^(core|io|eval|forest)$")
    export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
    # Leaks inside Mesa's libOSMesa only (the file says why).
    export LSAN_OPTIONS="suppressions=${PWD}/scripts/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    ;;
  thread)
    build_dir="${POSESYNTH_TSAN_BUILD_DIR:-build-tsan}"
    sanitize="-fsanitize=thread"
    targets=(posesynth_io_tests posesynth_render_tests posesynth_forest_tests
             posesynth_synth_tests posesynth_estimate_tests)
    select=(-R "ConcurrentLoadsShareOneCache|TwoRenderersInTwoThreads|RenderersSharingAThread|TrainingDependsOnTheSeedNotOnTheThreads|TrainsSavesAndVisualisesBesideTheTruth|IsDeterministicForASeedWhateverTheThreads|WritesRigidPosesAndAnOverlayPerFrame|ShardsConcatenateToTheSingleRun")
    # Reports inside uninstrumented libraries only (the file says why), and
    # libomp's barriers made visible through LLVM's Archer.
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=${PWD}/scripts/tsan.supp"
    archer=$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | head -n 1)
    if [[ -z "${archer}" ]]; then
      echo "sanitize.sh: LLVM's libarcher.so (package libomp-dev) is missing" >&2
      exit 1
    fi
    export OMP_TOOL_LIBRARIES="${archer}"
    ;;
  *)
    echo "usage: scripts/sanitize.sh [thread]" >&2
    exit 2
    ;;
esac

cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="${sanitize} -fno-omit-frame-pointer" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_EXE_LINKER_FLAGS="${sanitize}" \
  -DCMAKE_SHARED_LINKER_FLAGS="${sanitize}" \
  -DPOSESYNTH_BUILD_BENCHMARKS=OFF
cmake --build "${build_dir}" -j "${jobs}" --target "${targets[@]}"

# llvmpipe renders on the calling thread, as in scripts/test.sh.
export LP_NUM_THREADS=0
ctest --test-dir "${build_dir}" --output-on-failure -j "${jobs}" \
  --timeout 1800 "${select[@]}"
