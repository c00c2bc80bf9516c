#!/usr/bin/env bash
# The test command (README, .ci/run). Four stages, in this order:
#   1. format: scripts/check_format.sh — clang-format-14 must change no tracked C++ file (a few
#      seconds). A diff does not stop the run: the build and the tests still run, so one CI run
#      reports everything; the command fails at the end.
#   2. build (scripts/build.sh: tests, benchmarks and examples) and the whole suite with ctest,
#      including the package test (install, then build a consumer project against it) and the
#      report's browser test (headless Chromium). A failed build stops here.
#   3. sanitizers: scripts/sanitize.sh — the fast tests (label `fast`) built with ASan+UBSan in
#      build-asan/ and run there.
#   4. fuzzing: scripts/fuzz.sh — each reader's libFuzzer harness (fuzz/) built with clang-14 in
#      build-fuzz/ and run for TABLECLEAR_FUZZ_SECONDS (default 20) seconds; skipped, and
#      counted as passed, where clang-14 or libclang-rt-14-dev is missing.
# Exit 0 only when all four passed. Options: --no-asan skips stages 3 and 4 (local iterations;
# CI runs them: both are sanitizer builds), --no-fuzz skips stage 4 alone, --asan-only runs
# stage 3 alone.
set -euo pipefail
cd "$(dirname "$0")/.."
asan=1
fuzz=1
case "${1:-}" in
  "") ;;
  --no-asan) asan=0; fuzz=0 ;;
  --no-fuzz) fuzz=0 ;;
  --asan-only) exec bash scripts/sanitize.sh ;;
  *) echo "usage: $0 [--no-asan|--no-fuzz|--asan-only]" >&2; exit 2 ;;
esac

failed=()
t0=$SECONDS
bash scripts/setup.sh
bash scripts/check_format.sh || failed+=("format (scripts/check_format.sh --diff shows it)")
t_format=$((SECONDS - t0))

t0=$SECONDS
bash scripts/build.sh
t_build=$((SECONDS - t0))
t0=$SECONDS
ctest --test-dir build --output-on-failure -j "$(nproc)" || failed+=("tests (ctest --test-dir build)")
t_tests=$((SECONDS - t0))

t_asan=0
if [ $asan -eq 1 ]; then
  t0=$SECONDS
  bash scripts/sanitize.sh || failed+=("sanitizers (scripts/sanitize.sh)")
  t_asan=$((SECONDS - t0))
fi

t_fuzz=0
if [ $fuzz -eq 1 ]; then
  t0=$SECONDS
  bash scripts/fuzz.sh --seconds "${TABLECLEAR_FUZZ_SECONDS:-20}" ||
    failed+=("fuzzing (scripts/fuzz.sh)")
  t_fuzz=$((SECONDS - t0))
fi

echo "test: format ${t_format} s, build ${t_build} s, tests ${t_tests} s, sanitizers ${t_asan} s," \
     "fuzzing ${t_fuzz} s"
if [ ${#failed[@]} -ne 0 ]; then
  printf 'test: FAILED: %s\n' "${failed[@]}" >&2
  exit 1
fi
echo "test: all passed"
