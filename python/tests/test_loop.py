"""The loop driven from Python: an environment written in Python (as a user's real robot would
be) that moves objects by decree, and the simulated environments."""

import json

import numpy as np
import pytest

import tableclear
from conftest import timing_free


class DecreeEnvironment:
    """A table whose objects move by decree: a grasp removes the object under the gripper, a push
    translates it (and whatever stands on it) by the gripper's travel less the pushing offset.
    The camera is tableclear's virtual depth camera, with noise."""

    PUSHING_OFFSET_M = 0.05

    def __init__(self, scene, with_ground_truth=True):
        self.scene = scene.copy()
        self.observations = 0
        self.executed = []
        if not with_ground_truth:
            self.ground_truth = None  # a real robot knows no ground truth

    def observe(self):
        self.observations += 1
        return tableclear.render_depth(self.scene, seed=self.observations)

    def ground_truth(self):
        return self.scene

    def _object_at(self, xy):
        objects = self.scene.objects
        return min(objects, key=lambda o: np.linalg.norm(o.xyz[:2] - xy))

    def execute(self, action, target):
        assert isinstance(action, tableclear.ActionCommand)
        assert isinstance(target, tableclear.Object)
        self.executed.append(action.text)
        waypoints = dict(action.waypoints)
        obj = self._object_at(target.centroid[:2])
        if action.kind == "grasp":
            assert set(waypoints) >= {"approach", "grasp", "post-grasp"}
            # The gripper closes at "grasp": it must be over the object.
            assert np.linalg.norm(waypoints["grasp"][:3, 3][:2] - obj.xyz[:2]) < 0.05
            self.scene.remove(obj.name)
            return tableclear.ExecutionReport(grasp_succeeded=True, removed=[obj.name],
                                              moved=[obj.name])
        travel = waypoints["final"][:3, 3] - waypoints["pushing"][:3, 3]
        travel[2] = 0.0
        length = np.linalg.norm(travel)
        delta = travel / length * max(0.0, length - self.PUSHING_OFFSET_M)
        riders = [o.name for o in self.scene.objects
                  if o.name != obj.name and o.xyz[2] > obj.xyz[2]
                  and np.linalg.norm(o.xyz[:2] - obj.xyz[:2]) < 0.04]
        for name in [obj.name] + riders:
            self.scene.move(name, delta)
        return {"moved": [obj.name] + riders}


def test_a_python_environment_clears_the_default_scene():
    scene = tableclear.load_scene()
    env = DecreeEnvironment(scene)
    options = tableclear.LoopOptions.for_scene(scene, arm="floating", prediction=False)
    loop = tableclear.Loop(env, tableclear.Robot.wam(scene), options)
    run = loop.run()
    assert run.success and run.cleared and run.stop == "cleared", run.stop
    assert sorted(run.removed) == sorted(scene.object_names)
    assert run.grasps == len(scene.object_names)
    assert run.actions == len(env.executed) == run.grasps + run.pushes
    assert len(loop.trace) == run.iterations == run.actions  # the stop came before planning
    first = json.loads(loop.trace[0])
    assert first["iteration"] == 1 and first["action"]
    summary = json.loads(loop.summary_json())
    assert summary["success"] is True and summary["actions"] == run.actions


def test_without_ground_truth_the_loop_stops_on_what_it_sees():
    scene = tableclear.load_scene(None)
    env = DecreeEnvironment(scene, with_ground_truth=False)
    env.ground_truth = lambda: None
    loop = tableclear.Loop(env, options=tableclear.LoopOptions.for_scene(
        scene, arm="floating", prediction=False))
    steps = []
    while not loop.done:
        steps.append(loop.step())
    assert steps[-1]["stop"] == "cleared"
    assert all(s["stop"] is None and s["record"] for s in steps[:-1])
    assert not env.scene.objects


def test_execute_may_return_none_and_the_loop_trusts_it():
    scene = tableclear.load_scene()

    class Trusting(DecreeEnvironment):
        def execute(self, action, target):
            super().execute(action, target)
            return None

    run = tableclear.Loop(Trusting(scene), options=tableclear.LoopOptions.for_scene(
        scene, arm="floating", prediction=False)).run()
    assert run.success


def test_an_error_in_the_python_environment_reaches_the_caller():
    scene = tableclear.load_scene()

    class Broken(DecreeEnvironment):
        def execute(self, action, target):
            raise RuntimeError("the arm's controller is off")

    loop = tableclear.Loop(Broken(scene), options=tableclear.LoopOptions.for_scene(
        scene, arm="floating", prediction=False))
    with pytest.raises(RuntimeError, match="controller is off"):
        loop.run()


def test_bad_environments_are_refused():
    with pytest.raises(TypeError, match="observe"):
        tableclear.Loop(object())

    class WrongFrame(DecreeEnvironment):
        def observe(self):
            return np.zeros((480, 640))

    with pytest.raises(TypeError, match="Frame"):
        tableclear.Loop(WrongFrame(tableclear.load_scene())).step()

    class BadReport(DecreeEnvironment):
        def execute(self, action, target):
            return {"removed": [], "teleported": True}

    scene = tableclear.load_scene()
    loop = tableclear.Loop(BadReport(scene), options=tableclear.LoopOptions.for_scene(
        scene, arm="floating", prediction=False))
    with pytest.raises(ValueError, match="teleported"):
        loop.run()


def test_the_kinematic_simulation_from_python_is_the_clis(cli, tmp_path):
    scene = tableclear.load_scene()
    env = tableclear.SimEnvironment(scene, physics="kinematic", seed=1)
    loop = tableclear.Loop(env)
    run = loop.run()
    cli("run", "--physics", "kinematic", "--seed", "1", "--out", tmp_path, "--quiet",
        check=False)
    with open(tmp_path / "trace.jsonl") as f:
        cli_trace = [json.loads(line) for line in f]
    with open(tmp_path / "summary.json") as f:
        cli_summary = json.load(f)
    assert run.actions > 0
    assert [timing_free(json.loads(t)) for t in loop.trace] == [timing_free(t) for t in cli_trace]
    assert (run.stop, run.actions, sorted(run.removed)) == (
        cli_summary["stop"], cli_summary["actions"], sorted(cli_summary["removed"]))
    assert timing_free(json.loads(loop.summary_json())) == timing_free(cli_summary)


def test_the_mujoco_simulation_from_python_is_the_clis(data_dir, cli, tmp_path):
    path = str(data_dir / "scenes/thesis/simple3_1.json")
    scene = tableclear.load_scene(path)
    loop = tableclear.Loop(tableclear.SimEnvironment(scene, physics="mujoco", arm="floating"))
    run = loop.run()
    assert run.success
    cli("run", path, "--arm", "floating", "--out", tmp_path, "--quiet")
    with open(tmp_path / "trace.jsonl") as f:
        cli_trace = [timing_free(json.loads(line)) for line in f]
    assert [timing_free(json.loads(t)) for t in loop.trace] == cli_trace


def test_ctrl_c_stops_a_step_and_raises_keyboard_interrupt():
    """SIGINT while Loop.step runs without the GIL: the step's work stops within a moment and
    KeyboardInterrupt reaches the caller; the loop is done, stopped as 'cancelled'. The signal
    comes from a timer thread 0.3 s in, while the first step (its first frame alone sets up the
    renderer) is still running."""
    import os
    import signal
    import threading
    import time

    env = tableclear.SimEnvironment(tableclear.load_scene(), physics="mujoco", arm="floating")
    loop = tableclear.Loop(env)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        loop.step()
    print(f"[ figures ] Loop.step raised KeyboardInterrupt {time.monotonic() - t0 - 0.3:.3f} s "
          "after SIGINT")
    timer.join()
    assert loop.done
    assert loop.result.stop == "cancelled"
    assert loop.result.actions == 0
