#!/usr/bin/env python3
"""Measure the clearance a top-down grasp needs from a neighbour (issue 32).

A 5 cm wide box is grasped (grasp-only, the WAM in MuJoCo, point-cloud perception) beside a
neighbour whose near face is GAP metres from the open finger's outer face. For each gap, neighbour
height and seed, the run reports whether the target was binned and how far the neighbour moved
(its true position before and after, from the trace). The smallest gap at which every grasp
succeeded and no neighbour moved more than --moved-mm is the measured clearance: the planner's
grasp_clearance_m (pipeline/loop_options.hpp) is set from it.

    python3 scripts/grasp_clearance_sweep.py --bin build/apps/tableclear/tableclear \
        --out docs/experiments/grasp-clearance

Writes OUT/results.md and OUT/results.csv. Needs only the tableclear binary.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

# The gripper of geometry/gripper.hpp: open fingers 7 cm apart, 3 cm thick.
OPENING_M = 0.07
FINGER_WIDTH_M = 0.03
TARGET = {"size": [0.08, 0.05, 0.06], "xyz": [0.55, 0.0, 0.03]}  # grasped across its 5 cm (y)


def scene(gap_m, neighbour_h_m):
    finger_outer = 0.5 * OPENING_M + FINGER_WIDTH_M  # from the target's centre, along y
    ny = finger_outer + gap_m + 0.04  # the neighbour is 8 cm across y
    return {
        "format": "tableclear-scene/1",
        "name": f"gap{gap_m * 1000:.1f}mm_h{neighbour_h_m * 100:.0f}cm",
        "table": {"center": [0.75, 0.0], "size": [1.2, 1.0]},
        "camera": {"xyz": [0.6, 0.0, 0.7], "look_at": [0.6, 0.0, 0.0], "width": 640,
                   "height": 480, "fovy_deg": 45},
        "robot": {"base_xyz": [0, 0, 0], "base_rpy": [0, 0, 0]},
        "bin": {"xyz": [0.4, -0.75, 0.0], "size": [0.3, 0.3, 0.2]},
        "objects": [
            {"name": "target", "shape": "box", "size": TARGET["size"], "xyz": TARGET["xyz"],
             "rpy": [0, 0, 0], "rgba": [0.8, 0.2, 0.2, 1], "mass": 0.15},
            {"name": "neighbour", "shape": "box", "size": [0.10, 0.08, neighbour_h_m],
             "xyz": [0.55, ny, 0.5 * neighbour_h_m], "rpy": [0, 0, 0],
             "rgba": [0.2, 0.3, 0.8, 1], "mass": 0.15},
        ],
    }


def run_one(binary, gap_m, h_m, seed, work, clearance_m):
    s = scene(gap_m, h_m)
    path = os.path.join(work, s["name"] + f"_s{seed}.json")
    out = os.path.join(work, s["name"] + f"_s{seed}")
    with open(path, "w") as f:
        json.dump(s, f)
    subprocess.run([binary, "run", path, "--out", out, "--strategy", "grasp-only", "--arm", "wam",
                    "--seed", str(seed), "--max-iterations", "3", "-q",
                    "--grasp-clearance", str(clearance_m)],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    start = s["objects"][1]["xyz"]
    moved_m, binned, clearance, perceived = 0.0, False, None, None
    try:
        lines = [json.loads(line) for line in open(os.path.join(out, "trace.jsonl"))]
    except OSError:
        return None
    for i, r in enumerate(lines):
        if i == 0:
            # The open gripper's distance to the neighbour as the planner saw it: the target is
            # the perceived object nearest its true centre.
            t = min(r["objects"], key=lambda o: math.dist(o["centroid"][:2], TARGET["xyz"][:2]))
            perceived = t.get("grasp", {}).get("clearance_m")
        if r.get("action") and clearance is None:
            clearance = r.get("rung", {}).get("grasp_clearance_m")
        if not r.get("action"):
            continue
        o = r.get("outcome", {})
        binned = binned or "target" in o.get("removed", [])
        after = [x for x in o.get("on_table_after", []) if x["name"] == "neighbour"]
        # A neighbour no longer on the table (knocked off, or binned with the target) moved.
        moved_m = max([moved_m] + [math.dist(x["xyz"][:2], start[:2]) for x in after]
                      + ([] if after else [math.inf]))
    summary = json.load(open(os.path.join(out, "summary.json")))
    return {"gap_mm": round(gap_m * 1000, 1), "neighbour_height_cm": round(h_m * 100), "seed": seed,
            "rung_clearance_mm": None if clearance is None else round(clearance * 1000, 1),
            "perceived_gap_mm": None if perceived is None else round(perceived * 1000, 1),
            "target_binned": binned, "neighbour_moved_mm": round(moved_m * 1000, 1),
            "actions": summary.get("actions"), "unplanned_arm_contacts":
                summary.get("unplanned_arm_contacts", 0)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bin", default="build/apps/tableclear/tableclear")
    p.add_argument("--out", default="out/grasp-clearance")
    p.add_argument("--gaps-mm", default="1,2.5,5,7.5,10,15,20")
    p.add_argument("--grasp-clearance", type=float, default=0.0005,
                   help="the planner's clearance during the sweep (run --grasp-clearance): small, "
                        "so that the grasp is tried at every gap")
    p.add_argument("--heights-cm", default="4,10")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--moved-mm", type=float, default=5.0)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for g in [float(x) / 1000 for x in a.gaps_mm.split(",")]:
            for h in [float(x) / 100 for x in a.heights_cm.split(",")]:
                for seed in range(1, a.seeds + 1):
                    r = run_one(a.bin, g, h, seed, work, a.grasp_clearance)
                    if r is None:
                        sys.exit(f"error: the run at gap {g} m, height {h} m, seed {seed} wrote no trace")
                    rows.append(r)
                    print(r, flush=True)
    with open(os.path.join(a.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    gaps = sorted({r["gap_mm"] for r in rows})
    ok = {g: all(r["target_binned"] and r["neighbour_moved_mm"] <= a.moved_mm
                 and r["unplanned_arm_contacts"] == 0 for r in rows if r["gap_mm"] == g)
          for g in gaps}
    measured = next((g for i, g in enumerate(gaps) if all(ok[h] for h in gaps[i:])), None)
    with open(os.path.join(a.out, "results.md"), "w") as f:
        f.write("# Grasp clearance sweep\n\n")
        f.write("- command: `python3 scripts/grasp_clearance_sweep.py " + " ".join(sys.argv[1:]) + "`\n")
        f.write(f"- a 8 x 5 x 6 cm box grasped across its 5 cm side beside a 10 x 8 cm neighbour; "
                f"gap = true distance from the open finger's outer face to the neighbour; "
                f"grasp-only, WAM in MuJoCo, point-cloud perception, {a.seeds} seeds each\n")
        f.write(f"- a run is clean when the target is binned, the neighbour moved at most "
                f"{a.moved_mm:g} mm and no arm link touched anything\n\n")
        f.write("| gap (mm) | neighbour height (cm) | grasps tried | clean runs | "
                "neighbour moved, max (mm) | gap as perceived (mm), min – max |\n")
        f.write("|---|---|---|---|---|---|\n")
        for g in gaps:
            for h in sorted({r["neighbour_height_cm"] for r in rows}):
                sel = [r for r in rows if r["gap_mm"] == g and r["neighbour_height_cm"] == h]
                clean = sum(r["target_binned"] and r["neighbour_moved_mm"] <= a.moved_mm
                            and r["unplanned_arm_contacts"] == 0 for r in sel)
                tried = [r for r in sel if r["rung_clearance_mm"] is not None]
                seen = [r["perceived_gap_mm"] for r in sel if r["perceived_gap_mm"] is not None]
                f.write(f"| {g:g} | {h} | {len(tried)}/{len(sel)} | {clean}/{len(sel)} | "
                        f"{max(r['neighbour_moved_mm'] for r in sel):g} | "
                        f"{(f'{min(seen):g} – {max(seen):g}') if seen else '–'} |\n")
        f.write(f"\nThe planner's clearance was {a.grasp_clearance * 1000:g} mm during the sweep "
                "(`run --grasp-clearance`), so that every grasp is tried; the perceived gap is the "
                "open gripper's distance to the neighbour in the planner's model (the trace's "
                "`grasp.clearance_m`).\n")
        f.write(f"\nSmallest gap from which every run is clean: "
                f"**{'none' if measured is None else f'{measured:g} mm'}**.\n")
    print("measured clearance:", measured, "mm")


if __name__ == "__main__":
    main()
