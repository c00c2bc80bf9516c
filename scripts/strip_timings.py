#!/usr/bin/env python3
"""Writes a trace.jsonl or summary.json without its timing keys (times_ms, timings_s, the
arm block's path_planning_ms_median and look_again's ms), one compact JSON document per line, keys in their
original order.

With the timings removed two runs with the same seed are byte-identical: this is what the golden
trace check (scripts/check_golden.sh) compares. Usage: strip_timings.py IN OUT
"""
import json
import sys

# "ms": the wall time of an auxiliary step inside an iteration (look_again.ms).
TIMING_KEYS = {"times_ms", "timings_s", "path_planning_ms_median", "ms"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: strip_timings.py IN OUT")
    src, dst = sys.argv[1], sys.argv[2]
    with open(src, encoding="utf-8") as f:
        text = f.read()
    # summary.json is one document over several lines; trace.jsonl is one document per line.
    try:
        docs = [json.loads(text)]
    except json.JSONDecodeError:
        docs = [json.loads(line) for line in text.splitlines() if line.strip()]
    with open(dst, "w", encoding="utf-8") as f:
        for d in docs:
            f.write(json.dumps(strip(d), separators=(",", ":"), ensure_ascii=False) + "\n")


if __name__ == "__main__":
    main()
