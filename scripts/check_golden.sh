#!/usr/bin/env bash
# Golden traces: runs `tableclear run` on fixed seeds — the embedded default scene, the four
# thesis scenes and a generated 10-object scene, MuJoCo physics and point-cloud perception (the
# main job's defaults) — and compares trace.jsonl and summary.json, with their timing keys
# removed, byte for byte with the ones stored in tests/golden/.
# They were re-recorded for issue 16 (the arm in the loop, the thesis's camera pose): a change
# that is meant to keep behaviour must keep them. A change meant to alter behaviour re-records
# them with --update and says why in its commit.
#
# Usage: scripts/check_golden.sh [BUILD_DIR] [--update] [--only NAME]
#   BUILD_DIR  holds apps/tableclear/tableclear (default: build)
# Exit code: 0 all equal, 1 a difference (the first differing line is printed), 2 usage.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="build"
update=0
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --update) update=1 ;;
    --only) only="$2"; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) build="$1" ;;
  esac
  shift
done
case "$build" in /*) ;; *) build="$root/$build" ;; esac
cli="$build/apps/tableclear/tableclear"
[ -x "$cli" ] || { echo "check_golden: no CLI at $cli (build first)" >&2; exit 2; }
thesis="$root/data/scenes/thesis"
golden="$root/tests/golden"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# name:scene (empty = the embedded default scene)
runs=("default:" "comparison1:$thesis/comparison1.json" "simple3_1:$thesis/simple3_1.json"
      "simple4_1:$thesis/simple4_1.json" "simple5_1:$thesis/simple5_1.json"
      "clutter10:$golden/clutter10_seed7.json")

run_one() {
  local name="$1" scene="$2" rc=0
  local args=(run --seed 1 --out "$work/$name" -q)
  [ -n "$scene" ] && args=(run "$scene" --seed 1 --out "$work/$name" -q)
  "$cli" "${args[@]}" || rc=$?
  echo "$rc" > "$work/$name.rc"
  python3 "$root/scripts/strip_timings.py" "$work/$name/trace.jsonl" "$work/$name.trace.jsonl"
  python3 "$root/scripts/strip_timings.py" "$work/$name/summary.json" "$work/$name.summary.jsonl"
}

# Two at a time (CI has two cores).
pids=()
for r in "${runs[@]}"; do
  name="${r%%:*}"; scene="${r#*:}"
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  run_one "$name" "$scene" &
  pids+=($!)
  if [ ${#pids[@]} -ge 2 ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done

status=0
for r in "${runs[@]}"; do
  name="${r%%:*}"
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  for kind in trace summary; do
    got="$work/$name.$kind.jsonl"
    want="$golden/$name.$kind.jsonl"
    if [ "$update" = 1 ]; then cp "$got" "$want"; continue; fi
    if [ ! -f "$want" ]; then echo "check_golden: $name: no stored $kind ($want)"; status=1; continue; fi
    if cmp -s "$got" "$want"; then
      echo "check_golden: $name $kind: identical ($(wc -l < "$want") lines)"
    else
      status=1
      line=$(cmp "$got" "$want" | sed -n 's/.* line \([0-9]*\)$/\1/p' || true)
      echo "check_golden: $name $kind: DIFFERS from line ${line:-?} (exit code $(cat "$work/$name.rc"))"
      python3 - "$got" "$want" "${line:-1}" <<'PY'
import json, sys
got, want, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
a = open(got).read().splitlines(); b = open(want).read().splitlines()
if n > len(a) or n > len(b):
    print(f"  lines: got {len(a)}, stored {len(b)}"); sys.exit()
x, y = json.loads(a[n-1]), json.loads(b[n-1])
def diff(p, u, v):
    if type(u) != type(v): print(f"  {p}: got {u!r:.200} stored {v!r:.200}"); return True
    if isinstance(u, dict):
        for k in list(dict.fromkeys(list(u) + list(v))):
            if diff(f"{p}.{k}", u.get(k), v.get(k)): return True
        return False
    if isinstance(u, list):
        if len(u) != len(v): print(f"  {p}: length got {len(u)} stored {len(v)}"); return True
        return any(diff(f"{p}[{i}]", s, t) for i, (s, t) in enumerate(zip(u, v)))
    if u != v: print(f"  {p}: got {u!r:.200} stored {v!r:.200}"); return True
    return False
diff(f"line {n}", x, y)
PY
    fi
  done
done
[ "$update" = 1 ] && echo "check_golden: stored in $golden"
exit $status
