"""state(), plan() and reach() through Python equal the CLI's documents on the thesis scenes."""

import numpy as np
import pytest

import tableclear
from conftest import read_json, timing_free

THESIS = ["simple3_1", "simple4_1", "simple5_1", "comparison1"]


@pytest.mark.parametrize("name", THESIS)
def test_state_and_plan_equal_the_cli(name, data_dir, cli, tmp_path):
    path = str(data_dir / "scenes/thesis" / f"{name}.json")
    s = tableclear.state(tableclear.load_scene(path))
    state_json = tmp_path / "state.json"
    cli("state", path, "--json", state_json, "--quiet")
    assert timing_free(s.document) == timing_free(read_json(state_json))

    p = tableclear.plan(s)
    plan_json = tmp_path / "plan.json"
    cli("plan", "--state", state_json, "--json", plan_json, "--quiet", check=False)
    assert timing_free(p.document) == timing_free(read_json(plan_json))
    assert p.status in ("solved", "unsolvable")
    if p.solved:
        pushes = {(q["object"], q["dir"]): q["cost"] for q in s.document["pushes"]}
        assert p.cost == sum(1 if a.kind == "grasp" else pushes[(a.object, a.direction)]
                             for a in p.actions)
        assert [a.text for a in p.actions] == p.plan


def test_state_facts_name_objects():
    s = tableclear.state(tableclear.load_scene())
    names = set(s.object_names)
    assert len(names) == 7
    for top, bottom in s.on:
        assert top in names and bottom in names
    assert s.on, "the default scene has a stack"
    for blocker, pushed, d in s.block_push:
        assert {blocker, pushed} <= names and d in ("dir1", "dir2", "dir3", "dir4")


def test_state_from_perceived_objects():
    scene = tableclear.load_scene()
    frame = tableclear.render_depth(scene, seed=1)
    seen = tableclear.perceive(frame.points(), frame.camera_pose, colors=frame.rgb)
    s = tableclear.state(seen)
    assert s.object_names == [o.name for o in seen.objects]
    s2 = tableclear.state(seen.objects, table=seen.table)
    assert timing_free(s2.document) == timing_free(s.document)
    with pytest.raises(tableclear.UsageError, match="table"):
        tableclear.state(seen.objects)


def test_reach_the_first_action_of_the_plan():
    scene = tableclear.load_scene()
    s = tableclear.state(scene)
    p = tableclear.plan(s)
    first = p.actions[0]
    r = tableclear.reach(s, first)
    wps = tableclear.waypoints(s, first)
    assert r.reachable, r.why
    assert len(r.joints) == len(wps)
    robot = tableclear.Robot.wam(scene)
    assert robot.dof == 7
    # The joints reach the waypoints: forward kinematics puts the TCP on each one (up to the
    # two-finger symmetry: the gripper may be turned by pi about its approach axis).
    for (name, pose), q in zip(wps, r.joints):
        tcp = robot.forward(q)
        assert np.linalg.norm(tcp[:3, 3] - pose[:3, 3]) < 2e-3, name
        assert abs(abs(np.dot(tcp[:3, 2], pose[:3, 2])) - 1.0) < 1e-3, name


def test_actions_by_name():
    s = tableclear.state(tableclear.load_scene())
    a = tableclear.Action.push(s.object_names[0], "dir2")
    assert a.kind == "push" and a.direction == "dir2" and a.object == s.object_names[0]
    r = tableclear.reach(s, tableclear.Action.grasp(s.object_names[0]))
    assert isinstance(r.reachable, bool)
    with pytest.raises(tableclear.UsageError, match="no object"):
        tableclear.reach(s, tableclear.Action.grasp("nope"))
    with pytest.raises(tableclear.UsageError, match="dir"):
        tableclear.Action.push("o1", "dir7")
    opts = tableclear.PlannerOptions()
    opts.heuristic = "blind"
    assert tableclear.plan(s, opts).cost == tableclear.plan(s).cost
