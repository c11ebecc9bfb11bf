#!/usr/bin/env bash
# robustness.sh - the robustness checks for CI (docs/VERIFICATION.md, "The sanitizer
#   build" and "Fuzzing"):
#   1. the whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer
#      (gcc, -DJIBSIM_SANITIZE=ON, in ./build-asan) and run through CTest: any report fails;
#   2. the libFuzzer targets (clang, -DJIBSIM_FUZZ=ON, in ./build-fuzz), each run for
#      JIBSIM_FUZZ_SECONDS (default 60 s) with inputs up to 128 KiB: fuzz_scenario (scenario
#      text and --set overrides, seeds tests/fuzz/corpus/) and fuzz_cli (--set values, sweep
#      axes, optimiser specs, journal rows; seeds tests/fuzz/corpus_cli/). A crash, a
#      sanitizer report or a hang fails.
# Installs the build dependencies (scripts/lib.sh), clang and its fuzzer/sanitizer
# runtimes from Debian's archive when missing (as root). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
fuzz_seconds=${JIBSIM_FUZZ_SECONDS:-60}
jobs=$(nproc)

# the build dependencies, clang and libclang-rt (libFuzzer, ASan and UBSan runtimes for clang)
require_packages robustness "${jibsim_build_packages[@]}" clang libclang-rt-14-dev

# 1. the tests under AddressSanitizer + UndefinedBehaviorSanitizer; leaks are errors too
echo "robustness: sanitizer build (build-asan)"
cmake -S . -B build-asan -DJIBSIM_SANITIZE=ON -DJIBSIM_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Left out: tests that repeat, on the code paths shorter tests already run under the
# sanitizers, an integration ten times as long (the quarter turn with sway feedback, the
# 164 runs of the four-movement study), and the build of the installed package's example,
# which compiles rather than runs the library. test.sh runs all of them.
long_tests='^(SlewControl\.QuarterTurnWithSwayDampingLeavesFiveTimesLessRopeAngle|StudySlewing\.TheCasesAreBuiltOverFourMovements|install\.example)$'
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 600 -E "$long_tests"

# 2. short fuzz runs; the corpora they grow stay in build-fuzz/, the seeds are not touched.
#    Inputs up to 128 KiB (libFuzzer's default cap is 4 KiB), so that deep keys and nesting
#    (tests/fuzz/scenario.dict, corpus/deep_structures.toml) fit.
cmake -S . -B build-fuzz -DJIBSIM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build build-fuzz -j"$jobs"
mkdir -p build-fuzz/artifacts
fuzz() {  # fuzz TARGET SEEDS [DICT]
  local target=$1 seeds=$2 dict=${3:-}
  echo "robustness: fuzzing ${target} for ${fuzz_seconds} s (build-fuzz)"
  mkdir -p "build-fuzz/corpus-${target}"
  build-fuzz/"${target}" -max_total_time="$fuzz_seconds" -max_len=131072 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 ${dict:+-dict="$dict"} \
    -artifact_prefix=build-fuzz/artifacts/ "build-fuzz/corpus-${target}" "$seeds" 2>"build-fuzz/${target}.log" \
    || { tail -n 60 "build-fuzz/${target}.log" >&2; echo "robustness: ${target} found a failure" >&2; exit 1; }
  grep -E "^(Done|stat::number_of_executed_units)" "build-fuzz/${target}.log" || true
}
fuzz fuzz_scenario tests/fuzz/corpus tests/fuzz/scenario.dict
fuzz fuzz_cli tests/fuzz/corpus_cli tests/fuzz/scenario.dict
echo "robustness: all checks passed"
