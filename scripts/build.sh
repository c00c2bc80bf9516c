#!/usr/bin/env bash
# Configures and builds tableclear into build/ (Release; tests, benchmarks and examples on).
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths inside the checkout hash relative to it: a fresh clone elsewhere (CI's) reuses the
  # objects another clone compiled, instead of rebuilding PCL- and MuJoCo-heavy files cold.
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTABLECLEAR_BUILD_TESTS=ON \
  -DTABLECLEAR_BUILD_BENCHMARKS=ON -DTABLECLEAR_BUILD_EXAMPLES=ON "${launcher[@]}" "$@" >/dev/null
cmake --build build -j "$(nproc)"
