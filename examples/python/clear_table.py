#!/usr/bin/env python3
"""Clear a table through an environment written in Python.

The loop (perceive, state, plan, reach, act, look again) is tableclear's; the world it acts on is
this file's `DecreeTable`: objects move by decree (a grasp removes the object, a push slides it),
and the camera is tableclear's virtual depth camera. Replace DecreeTable by `RobotTable` below
(your camera driver and arm controller) and the same loop clears a real table.

    PYTHONPATH=build/python python3 examples/python/clear_table.py [SCENE.json] [--seed N]
    PYTHONPATH=build/python python3 examples/python/clear_table.py --mujoco   # simulated physics
"""

import argparse
import json
import sys

import numpy as np

import tableclear


class DecreeTable:
    """A table whose objects move by decree. Any object with observe() and execute() will do."""

    PUSHING_OFFSET_M = 0.05  # the gap between gripper and object at the pushing pose

    def __init__(self, scene, seed=1):
        self.scene = scene.copy()
        self.seed = seed
        self.frames = 0

    def observe(self):
        """A depth frame of the table now (tableclear.Frame: depth H x W in metres, intrinsics,
        camera_pose = camera optical frame -> scene frame, optional rgb)."""
        self.frames += 1
        return tableclear.render_depth(self.scene, seed=self.seed * 1000 + self.frames)

    def ground_truth(self):
        """Optional: what is really on the table (a simulator knows; a robot returns None)."""
        return self.scene

    def execute(self, action, target):
        """Carry out `action` (tableclear.ActionCommand) on the perceived `target`
        (tableclear.Object). Returns what happened (an ExecutionReport, a dict, or None for
        'done as commanded')."""
        true_object = min(self.scene.objects,
                          key=lambda o: np.linalg.norm(o.xyz[:2] - target.centroid[:2]))
        if action.kind == "grasp":
            self.scene.remove(true_object.name)
            return tableclear.ExecutionReport(grasp_succeeded=True, removed=[true_object.name])
        waypoints = dict(action.waypoints)
        travel = waypoints["final"][:3, 3] - waypoints["pushing"][:3, 3]
        travel[2] = 0.0
        length = np.linalg.norm(travel)
        self.scene.move(true_object.name, travel / length * max(0.0, length - self.PUSHING_OFFSET_M))
        return {"moved": [true_object.name]}


class RobotTable:
    """The shape of a real robot's environment (not run here). Frames: the scene frame is the
    robot's base frame with z up and the table top at z = 0 (or any frame you calibrated the
    camera into: `tableclear calibrate hand-eye`)."""

    def __init__(self, camera, arm, camera_pose):
        self.camera, self.arm, self.camera_pose = camera, arm, camera_pose

    def observe(self):
        depth, rgb = self.camera.capture()              # H x W metres, H x W x 3 uint8
        k = self.camera.intrinsics                      # fx, fy, cx, cy of the depth image
        return tableclear.Frame(depth, tableclear.Intrinsics(depth.shape[1], depth.shape[0],
                                                             k.fx, k.fy, k.cx, k.cy),
                                self.camera_pose, rgb)

    def execute(self, action, target):
        # action.waypoints: [(name, 4 x 4 gripper pose in the scene frame)]; the gripper frame
        # has +z along the approach and +y along the closing direction.
        # grasp: open, move through approach -> grasp, close, -> post-grasp, drop in the bin.
        # push: close, move to pre-push, then in straight lines pushing -> midway -> final,
        # -> post-push. action.joints has the arm's IK solution at each waypoint (where the loop
        # checked reach with your robot model); action.segments the planned motion, if any.
        for name, pose in action.waypoints:
            self.arm.move_to(pose, straight=name in ("grasp", "pushing", "midway", "final"))
            if name == "grasp":
                self.arm.close_gripper()
        return None  # done as commanded: the next observation shows what really happened


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("scene", nargs="?", help="tableclear-scene/1 file (default: embedded)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--mujoco", action="store_true",
                        help="tableclear's MuJoCo simulation (floating gripper) instead of "
                             "the Python table")
    parser.add_argument("--summary", help="write the run's summary.json here")
    args = parser.parse_args()

    try:
        scene = tableclear.load_scene(args.scene)
    except tableclear.Error as e:
        print(f"clear_table: {e}", file=sys.stderr)
        return e.exit_code
    if args.mujoco:
        env = tableclear.SimEnvironment(scene, physics="mujoco", arm="floating", seed=args.seed)
        options = None  # the CLI's options for that environment
    else:
        env = DecreeTable(scene, args.seed)
        options = tableclear.LoopOptions.for_scene(scene, arm="floating", seed=args.seed,
                                                   prediction=False)
    loop = tableclear.Loop(env, tableclear.Robot.wam(scene), options)
    print(f"scene '{scene.name}': {len(scene.objects)} objects")
    while not loop.done:
        step = loop.step()
        record = step["record"]
        if record:
            outcome = record.get("outcome", {})
            print(f"  {record['iteration']:2d}: saw {len(record.get('objects', []))} objects, "
                  f"{(record.get('action') or {}).get('text', '-'):<22} "
                  f"removed {outcome.get('removed', [])}")
    run = loop.result
    print(f"stop: {run.stop}; {run.actions} actions ({run.pushes} pushes, {run.grasps} grasps); "
          f"{'all objects in the bin' if run.success else 'NOT cleared'}")
    if args.summary:
        with open(args.summary, "w") as f:
            f.write(loop.summary_json())
    return 0 if run.success else 1


if __name__ == "__main__":
    sys.exit(main())
