#!/usr/bin/env bash
# The main job: build, then clear the embedded 7-object scene in the MuJoCo simulation — observe,
# perceive, plan, check reach, act, repeat — writing out/run/summary.json, trace.jsonl and the
# self-contained HTML report out/run/report.html.
# Extra arguments go to `tableclear run` (e.g. a scene file, --seed N, --out DIR).
# Exit code: 0 when the table was cleared, 10–13 when not (see the README).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/apps/tableclear/tableclear run --report --out out/run "$@"
