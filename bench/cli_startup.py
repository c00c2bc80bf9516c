#!/usr/bin/env python3
"""Whole-process start-to-exit times of the tableclear CLI, as a user sees them.

Runs each command 10 times (after one warm-up run, so the page cache holds the binaries) and
prints the median and the range of the wall time, the peak resident memory (ru_maxrss of the
child) and the number of shared libraries the program loads (ldd). Targets (issue 15):
--version <= 20 ms, plan and state on a thesis scene <= 50 ms, plan's peak memory <= 30 MiB.

Usage: bench/cli_startup.py [BUILD_DIR] [--runs N] [--markdown]
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def measure(cmd, runs):
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)  # warm-up
    walls, peaks = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(p.pid, 0)
        walls.append((time.perf_counter() - t0) * 1000.0)
        peaks.append(usage.ru_maxrss / 1024.0)  # KiB -> MiB
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            sys.exit(f"cli_startup: {' '.join(cmd)} exited {code}")
    return statistics.median(walls), min(walls), max(walls), statistics.median(peaks)


def shared_libraries(program):
    out = subprocess.run(["ldd", program], capture_output=True, text=True, check=False).stdout
    return sum(1 for line in out.splitlines() if "=>" in line or line.strip().startswith("/"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build", nargs="?", default=os.path.join(ROOT, "build"))
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--markdown", action="store_true", help="print a README table")
    a = ap.parse_args()
    cli_dir = os.path.join(os.path.abspath(a.build), "apps", "tableclear")
    cli = os.path.join(cli_dir, "tableclear")
    if not os.access(cli, os.X_OK):
        sys.exit(f"cli_startup: no CLI at {cli} (build first)")
    scene = os.path.normpath(os.path.join(ROOT, "data", "scenes", "thesis", "simple5_1.json"))
    cases = [
        ("tableclear --version", [cli, "--version"], cli),
        ("tableclear plan --scene simple5_1.json", [cli, "plan", "--scene", scene, "-q"], cli),
        ("tableclear state simple5_1.json", [cli, "state", scene, "-q"], cli),
        ("tableclear run --help (tableclear-sim)", [cli, "run", "--help"], os.path.join(cli_dir, "tableclear-sim")),
    ]
    rows = []
    for name, cmd, program in cases:
        median, lo, hi, peak = measure(cmd, a.runs)
        libs = shared_libraries(program) if os.path.exists(program) else 0
        rows.append((name, median, lo, hi, peak, libs))
    if a.markdown:
        print(f"| command ({a.runs} runs) | median | range | peak memory | shared libraries |")
        print("|---|---:|---:|---:|---:|")
        for name, median, lo, hi, peak, libs in rows:
            print(f"| `{name}` | {median:.1f} ms | {lo:.1f}–{hi:.1f} ms | {peak:.1f} MiB | {libs} |")
    else:
        for name, median, lo, hi, peak, libs in rows:
            print(f"{name:<42} median {median:7.1f} ms  ({lo:.1f}-{hi:.1f})  peak {peak:6.1f} MiB  {libs:3d} libs")


if __name__ == "__main__":
    main()
