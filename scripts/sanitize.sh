#!/usr/bin/env bash
# The test suite built with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and
# run there. Any finding (memory error, leak, undefined behaviour) fails its test.
#   bash scripts/sanitize.sh          the fast tests (ctest label `fast`: core, symbolic,
#                                     geometry, kinematics, reach, motion); scripts/test.sh runs
#                                     this after the normal suite (CI)
#   bash scripts/sanitize.sh --all    the whole suite: every test executable and the CLI
#                                     instrumented (perception, sim, pipeline, report, stereo,
#                                     calibration, the CLI's tests, golden traces, soak), all
#                                     but the labels `python` (the extension would need ASan's
#                                     runtime preloaded into an uninstrumented python3) and
#                                     `package` (a consumer project built against the installed,
#                                     uninstrumented-by-default package); docs/development.md
# Leaks inside the uninstrumented prebuilt libraries (OSMesa's llvmpipe, MuJoCo) are suppressed
# by scripts/lsan.supp, by library name only: a leak with our code on its stack is still one.
# Build type RelWithDebInfo at -O1 with line tables (-g1) and *with* asserts (no -DNDEBUG):
# -O1 is ASan's own advice and, measured on 2 cores with a cold ccache, the cheapest in all
# (build 410 s + tests 109 s, against 554 s + 85 s at -O2, on one busy machine; 217 s + 69 s
# on a quieter one: docs/development.md); line tables give the reports file and line; the
# invariants are checked.
# Further arguments go to ctest (e.g. -R Planner).
set -euo pipefail
cd "$(dirname "$0")/.."
all=0
if [ "${1:-}" = "--all" ]; then
  all=1
  shift
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths inside the checkout hash relative to it: a fresh clone elsewhere (CI's) reuses the
  # objects another clone compiled, instead of rebuilding PCL- and MuJoCo-heavy files cold.
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
fi
start=$SECONDS
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
  -DTABLECLEAR_SANITIZE=ON -DTABLECLEAR_BUILD_TESTS=ON -DTABLECLEAR_BUILD_BENCHMARKS=OFF \
  -DTABLECLEAR_BUILD_EXAMPLES=OFF -DTABLECLEAR_BUILD_PYTHON=OFF "${launcher[@]}" >/dev/null
if [ $all -eq 1 ]; then
  cmake --build build-asan -j "$(nproc)"
else
  # Only what the fast tests need: no PCL, OpenCV or MuJoCo code is compiled.
  cmake --build build-asan -j "$(nproc)" --target tableclear_fast_tests
fi
built=$SECONDS
# Leaks are findings too; UBSan stops at the first report (the build also has
# -fno-sanitize-recover), with a stack trace.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1}
if [ $all -eq 1 ]; then
  # Debian's libpcl_* are compiled as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives PCL's
  # classes an operator new that calls malloc (Eigen's aligned_malloc); in our C++17 code Eigen
  # makes that macro empty, so a PCL object made inside libpcl and destroyed here goes to the
  # global operator delete (e.g. the OrganizedNeighbor of StatisticalOutlierRemoval). ASan
  # reads that as malloc vs operator delete (71 reports on the first whole-suite run, all in PCL
  # types); with glibc both end in free, so it is harmless. The check stays on in the fast
  # part, which links no PCL.
  export ASAN_OPTIONS="$ASAN_OPTIONS:alloc_dealloc_mismatch=0"
fi
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
if [ $all -eq 1 ]; then
  ctest --test-dir build-asan -LE 'python|package' --output-on-failure -j "$(nproc)" "$@" ||
    status=$?
else
  ctest --test-dir build-asan -L fast --output-on-failure -j "$(nproc)" "$@" || status=$?
fi
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
exit $status
