#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (every module instrumented
# with AddressSanitizer and UndefinedBehaviorSanitizer, RelWithDebInfo with
# assertions on, in ${POSESYNTH_FUZZ_BUILD_DIR:-build-fuzz}) and runs each:
#   scripts/fuzz.sh [seconds_per_target]  fuzzes each target for that long
#                                         (default 60)
#   scripts/fuzz.sh 0                     replays each target over its
#                                         regression inputs and seed corpus,
#                                         without fuzzing
# A target starts from fuzz/regressions/<target>/ (inputs that once failed),
# fuzz/corpus/<target>/ (the seeds) and, when fuzzing, the inputs it found
# before (<build>/corpus/<target>/, where new ones go). A crash, leak,
# timeout, out-of-memory or sanitizer report fails the script; the input is
# saved under <build>/artifacts/<target>/ and the target's log printed. At the
# end it prints the executions per target and in all.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
if ! [[ "${seconds}" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh [seconds_per_target]" >&2
  exit 2
fi
bash scripts/install_deps.sh --sanitizers
build_dir="${POSESYNTH_FUZZ_BUILD_DIR:-build-fuzz}"
# Absolute, since a target may run in its scratch directory.
build_dir="$(mkdir -p "${build_dir}" && cd "${build_dir}" && pwd)"
jobs="${POSESYNTH_JOBS:-$(nproc)}"

targets=()
for source in fuzz/*_fuzzer.cc; do
  name="$(basename "${source}" .cc)"
  targets+=("${name%_fuzzer}")
done

sanitize="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all"
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="${sanitize} -fno-omit-frame-pointer" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPOSESYNTH_BUILD_FUZZERS=ON -DPOSESYNTH_BUILD_TESTS=OFF \
  -DPOSESYNTH_BUILD_BENCHMARKS=OFF
cmake --build "${build_dir}" -j "${jobs}" --target "${targets[@]/%/_fuzzer}"

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LP_NUM_THREADS=0
failed=()
executions=()
total=0
for target in "${targets[@]}"; do
  corpora=()
  for dir in "${PWD}/fuzz/regressions/${target}" "${PWD}/fuzz/corpus/${target}"; do
    if [ -d "${dir}" ]; then corpora+=("${dir}"); fi
  done
  options=(-print_final_stats=1 -timeout=10 -rss_limit_mb=2048)
  if [ "${seconds}" -eq 0 ]; then
    options+=(-runs=0)
  else
    mkdir -p "${build_dir}/corpus/${target}"
    corpora=("${build_dir}/corpus/${target}" "${corpora[@]}")
    options+=(-max_total_time="${seconds}")
  fi
  mkdir -p "${build_dir}/artifacts/${target}"
  options+=(-artifact_prefix="${build_dir}/artifacts/${target}/")
  log="${build_dir}/fuzz_${target}.log"
  echo "fuzz: ${target} (${seconds} s)"
  status=0
  "${build_dir}/fuzz/${target}_fuzzer" "${options[@]}" "${corpora[@]}" \
    >"${log}" 2>&1 || status=$?
  count="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}" | tail -1)"
  count="${count:-0}"
  executions+=("${target} ${count}")
  total=$((total + count))
  if [ "${status}" -ne 0 ]; then
    failed+=("${target}")
    echo "fuzz: ${target} failed (exit ${status}); the end of ${log}:"
    tail -n 60 "${log}"
  fi
done

echo
printf '%-16s %14s\n' target executions
for entry in "${executions[@]}"; do
  printf '%-16s %14s\n' ${entry}
done
printf '%-16s %14s\n' "all" "${total}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
