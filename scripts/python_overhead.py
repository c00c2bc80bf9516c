#!/usr/bin/env python3
"""What perceive() costs through Python against the C++ call alone, on a 640 x 480 capture.

    PYTHONPATH=build/python /usr/bin/python3 scripts/python_overhead.py [CLOUD.pcd] [--repeats N]

Both sides perceive the same organised cloud with the same options, alternately, N times each;
the Python side includes the NumPy -> C++ conversion of the cloud and the result's conversion
back (its objects and table). Prints the medians and the overhead: the median of the paired
differences, in ms and in percent of the C++ call (the README's figure).
"""

import argparse
import os
import statistics
import time
from pathlib import Path

import tableclear
from tableclear import _tableclear

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "data/captures/table_scene_mug_stereo_textured.pcd"


def main():
    p = argparse.ArgumentParser(description="perceive() through Python vs the C++ call")
    p.add_argument("cloud", nargs="?", default=str(DEFAULT))
    p.add_argument("--repeats", type=int, default=41)
    args = p.parse_args()
    points, colors = tableclear.read_cloud(args.cloud)
    print(f"cloud {os.path.basename(args.cloud)}: {points.shape[1]} x {points.shape[0]}")
    py_ms, cpp_ms = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        seen = tableclear.perceive(points, colors=colors, frame="table")
        _ = [o.top_points for o in seen.objects], seen.table.outline
        py_ms.append((time.perf_counter() - t0) * 1000.0)
        cpp_ms += _tableclear._perceive_cpp_ms(points, colors, "table", None, 1)
    py, cpp = statistics.median(py_ms), statistics.median(cpp_ms)
    paired = statistics.median(a - b for a, b in zip(py_ms, cpp_ms))
    print(f"perceive through Python: median {py:.1f} ms (min {min(py_ms):.1f})")
    print(f"perceive in C++ alone:   median {cpp:.1f} ms (min {min(cpp_ms):.1f})")
    # Each Python call is paired with the C++ call after it: the median of the differences is
    # the overhead with the machine's drifts (other processes, frequency) cancelled.
    print(f"overhead: {paired:+.2f} ms per call, {100.0 * paired / cpp:+.1f} % of the C++ call "
          f"(paired median over {args.repeats} pairs)")

if __name__ == "__main__":
    main()
