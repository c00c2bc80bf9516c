#!/usr/bin/env bash
# Ctrl-C on the long commands (issue 31, item 3): SIGINT to `tableclear run` and `tableclear
# bench` in the middle of their work stops them with exit 21, their files written and marked
# interrupted. The time from the signal to the exit is printed (not asserted: no test depends on
# wall-clock speed); a command that does not stop at all fails through `timeout`.
# Usage: test_interrupt.sh TABLECLEAR_CLI
set -uo pipefail
cli="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# interrupt NAME ARGS...: runs the CLI, sends SIGINT 5 s in, prints and returns its exit code.
interrupt() {
  local name="$1"; shift
  # Under timeout, which hands the SIGINT on to the command, as a watchdog (not a speed limit):
  # a command that ignores the signal is killed after 180 s (exit 137).
  timeout -s KILL 180 "$cli" "$@" > "$work/$name.out" 2> "$work/$name.err" &
  local pid=$!
  sleep 5
  kill -0 "$pid" 2>/dev/null || fail "$name ended before the signal: $(cat "$work/$name.err")"
  local t0 rc=0
  t0=$(date +%s.%N)
  kill -INT "$pid"
  wait "$pid" || rc=$?
  [ "$rc" -ne 137 ] || fail "$name did not stop on SIGINT (killed by the watchdog)"
  echo "[ figures ] $name: exit $rc, $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }') s after SIGINT"
  return "$rc"
}

rc=0; interrupt run run --out "$work/run" || rc=$?
[ "$rc" -eq 21 ] || fail "run: exit $rc, expected 21; stderr: $(cat "$work/run.err")"
grep -q '"interrupted": true' "$work/run/summary.json" || fail "run: summary.json not marked interrupted"
grep -q '"stop": "cancelled"' "$work/run/summary.json" || fail "run: stop is not cancelled"
[ -f "$work/run/trace.jsonl" ] || fail "run: no trace.jsonl"
grep -q 'interrupted' "$work/run.err" || fail "run: stderr does not say interrupted"

rc=0; interrupt bench bench --random 2 --objects 5 --strategies planner --jobs 1 --shard 1/1 \
  --out "$work/bench" -q || rc=$?
[ "$rc" -eq 21 ] || fail "bench: exit $rc, expected 21; stderr: $(cat "$work/bench.err")"
grep -q 'Interrupted' "$work/bench/results.md" || fail "bench: results.md not marked interrupted"
grep -q 'not_run' "$work/bench/results.csv" || fail "bench: no run left out as not_run"
[ ! -e "$work/bench/shard.json" ] || fail "bench: an interrupted shard wrote shard.json"
grep -q 'interrupted' "$work/bench.err" || fail "bench: stderr does not say interrupted"
echo "interrupt: run and bench stop on SIGINT with exit 21, their files marked interrupted"
