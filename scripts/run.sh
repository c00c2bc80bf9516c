#!/usr/bin/env bash
# The main job: build, then compute the symbolic state of the embedded default scene.
# Writes out/state.json and out/pddl/{domain,problem}.pddl. Extra arguments go to `tableclear state`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/apps/tableclear/tableclear state --json out/state.json --pddl-dir out/pddl "$@"
