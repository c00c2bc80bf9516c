#!/usr/bin/env bash
# The readers' libFuzzer harnesses (fuzz/, docs/development.md "Fuzzing"): builds build-fuzz/
# with clang-14 (libFuzzer + ASan + UBSan), then runs each harness in turn for a bounded time on a
# copy of its seed corpus (fuzz/corpus/NAME plus fuzz/regressions/NAME) in a temporary folder, so
# nothing is written into the checkout. Prints, per harness: execs, exec/s, corpus size before and
# after, crashes. Exits non-zero on any crash, timeout, OOM or leak, and keeps the temporary
# folder then, with the crash file's path in the output (minimise it, add it to
# fuzz/regressions/NAME/: docs/development.md).
#   scripts/fuzz.sh [--seconds N] [--runs N] [--only NAME] [--seed S] [--workers K] [--skip NAME]
#     --seconds N  each harness runs N seconds (default 60, unless --runs is given)
#     --runs N     each harness runs N inputs (-runs=N); with --seconds too, whichever ends first
#     --only NAME  one harness (scene objects state plan pddl pcd ply urdf calibration camera_pose
#                  tool_poses)
#     --seed S     libFuzzer's random seed (default 1: the same inputs in the same order on the
#                  same build; a time bound still ends where the machine's speed says)
#     --skip NAME  leave a harness out (repeatable), e.g. one whose finding is not fixed yet
#     --workers K  K fuzzing processes per harness (libFuzzer -fork=K; default 1): for the long
#                  runs of 10^7 inputs per reader on a machine with cores to spare
# Without clang-14 or libclang-rt-14-dev (libFuzzer's runtime) it says so and exits 0: the
# ordinary build's ctest replays the same harnesses on the regression files and corpora anyway.
set -euo pipefail
cd "$(dirname "$0")/.."

HARNESSES=(scene objects state plan pddl pcd ply urdf calibration camera_pose tool_poses)
# -max_len per harness: a little above the largest seed, so that the corpus is not cut short.
declare -A MAX_LEN=([scene]=8192 [objects]=16384 [state]=32768 [plan]=4096 [pddl]=8192
                    [pcd]=8192 [ply]=8192 [urdf]=16384 [calibration]=4096 [camera_pose]=2048
                    [tool_poses]=2048)
declare -A DICT=([scene]=json [objects]=json [state]=json [plan]=json [pddl]=pddl [pcd]=pcd
                 [ply]=ply [urdf]=urdf [calibration]=yaml [camera_pose]=json [tool_poses]=json)

seconds=""
runs=""
only=""
seed=1
workers=1
skip=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --workers) workers="$2"; shift 2 ;;
    --skip) skip+=("$2"); shift 2 ;;
    *) echo "usage: $0 [--seconds N] [--runs N] [--only NAME] [--seed S] [--workers K] [--skip NAME]" >&2; exit 2 ;;
  esac
done
if [ -z "$seconds" ] && [ -z "$runs" ]; then seconds=60; fi
limit=()
if [ -n "$runs" ]; then limit+=(-runs="$runs"); fi
if [ -n "$seconds" ]; then limit+=(-max_total_time="$seconds"); fi
limit+=(-seed="$seed")
if [ "$workers" -gt 1 ]; then limit+=(-fork="$workers"); fi
if [ -n "$only" ]; then
  if [ -z "${MAX_LEN[$only]:-}" ]; then
    echo "fuzz: unknown harness '$only' (one of: ${HARNESSES[*]})" >&2
    exit 2
  fi
  HARNESSES=("$only")
fi
if [ ${#skip[@]} -gt 0 ]; then
  kept=()
  for h in "${HARNESSES[@]}"; do
    [[ " ${skip[*]} " == *" $h "* ]] || kept+=("$h")
  done
  HARNESSES=("${kept[@]}")
fi

if ! command -v clang-14 >/dev/null 2>&1 || ! command -v clang++-14 >/dev/null 2>&1; then
  echo "fuzz: skipped: clang-14 is not installed (scripts/setup.sh installs it)"
  exit 0
fi
if ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz: skipped: libclang-rt-14-dev (libFuzzer's runtime) is not installed" \
       "(scripts/setup.sh installs it)"
  exit 0
fi

launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
fi
start=$SECONDS
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DTABLECLEAR_BUILD_FUZZERS=ON \
  -DTABLECLEAR_BUILD_TESTS=OFF -DTABLECLEAR_BUILD_BENCHMARKS=OFF -DTABLECLEAR_BUILD_EXAMPLES=OFF \
  -DTABLECLEAR_BUILD_PYTHON=OFF "${launcher[@]}" >/dev/null
targets=()
for h in "${HARNESSES[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}"
built=$((SECONDS - start))
echo "fuzz: build ${built} s"

work=$(mktemp -d "${TMPDIR:-/tmp}/tableclear-fuzz.XXXXXX")
# The harnesses that read a path write each input to $TMPDIR (fuzz/fuzz_common.hpp): in memory
# (/dev/shm) they run about 10 times faster than on this machine's /tmp.
inputs="$work"
if [ -d /dev/shm ] && [ -w /dev/shm ]; then inputs=$(mktemp -d /dev/shm/tableclear-fuzz.XXXXXX); fi
keep=0
cleanup() {
  if [ "$inputs" != "$work" ]; then rm -rf "$inputs"; fi
  if [ $keep -eq 0 ]; then rm -rf "$work"; fi
}
trap cleanup EXIT
export TMPDIR="$inputs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}  # third-party leaks

failed=()
for h in "${HARNESSES[@]}"; do
  mkdir -p "$work/corpus/$h" "$work/seeds/$h" "$work/artifacts/$h"
  cp -r fuzz/corpus/"$h"/. "$work/corpus/$h/"
  if [ -d fuzz/regressions/"$h" ]; then cp -r fuzz/regressions/"$h"/. "$work/seeds/$h/"; fi
  before=$(find "$work/corpus/$h" -type f | wc -l)
  log="$work/$h.log"
  t0=$SECONDS
  rc=0
  # New inputs go to the first folder (the copy of the corpus); the regressions seed only.
  build-fuzz/fuzz/fuzz_"$h" "$work/corpus/$h" "$work/seeds/$h" "${limit[@]}" \
    -rss_limit_mb=2048 -timeout=5 -max_len="${MAX_LEN[$h]}" -dict=fuzz/dict/"${DICT[$h]}".dict \
    -artifact_prefix="$work/artifacts/$h/" -print_final_stats=1 >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  after=$(find "$work/corpus/$h" -type f | wc -l)
  crashes=$(find "$work/artifacts/$h" -type f | wc -l)
  echo "fuzz: $h: ${execs:-?} execs in $((SECONDS - t0)) s, ${rate:-?} exec/s, corpus" \
       "$before -> $after files, crashes $crashes (exit $rc)"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    keep=1
    failed+=("$h")
    grep -E "^==[0-9]+==|ERROR|runtime error|SUMMARY|Test unit written|Base64|property broken" \
      "$log" | head -20 || true
    find "$work/artifacts/$h" -type f | sed 's/^/fuzz: crash file: /'
    echo "fuzz: log: $log"
  fi
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (files kept in $work)" >&2
  exit 1
fi
echo "fuzz: ${#HARNESSES[@]} harnesses, no crash"
