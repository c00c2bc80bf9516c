"""Bad input raises the documented exception: the CLI's message and exit-code class."""

import numpy as np
import pytest

import tableclear


def cli_error(cli, *args):
    r = cli(*args, check=False)
    prefix = "tableclear: error: "
    line = next(l for l in r.stderr.splitlines() if l.startswith(prefix))
    return r.returncode, line[len(prefix):]


def test_missing_scene_file(cli, tmp_path):
    path = str(tmp_path / "missing.json")
    with pytest.raises(tableclear.FileNotFound) as e:
        tableclear.load_scene(path)
    assert isinstance(e.value, FileNotFoundError) and e.value.exit_code == 31
    assert (e.value.exit_code, str(e.value)) == cli_error(cli, "state", path)


@pytest.mark.parametrize("text,cls", [
    ("{not json", tableclear.MalformedFile),
    ('{"format": "tableclear-scene/1", "objects": [{"name": "a", "shape": "sphere"}]}',
     tableclear.InvalidContent),
])
def test_bad_scene_files(cli, tmp_path, text, cls):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(cls) as e:
        tableclear.load_scene(str(path))
    assert (e.value.exit_code, str(e.value)) == cli_error(cli, "state", path)
    assert isinstance(e.value, tableclear.Error)


def test_bad_clouds():
    with pytest.raises(tableclear.InvalidContent, match="no points"):
        tableclear.perceive(np.zeros((0, 3)))
    with pytest.raises(tableclear.UsageError, match="N x 3"):
        tableclear.perceive(np.zeros((10, 2)))
    with pytest.raises(tableclear.UsageError, match="colors"):
        tableclear.perceive(np.zeros((10, 3)), colors=np.zeros((9, 3), dtype=np.uint8))
    rng = np.random.default_rng(1)
    noise = rng.uniform(-1, 1, size=(2000, 3))  # no plane in it
    with pytest.raises(tableclear.InvalidContent):
        tableclear.perceive(noise)
    seen = tableclear.perceive(noise, check=False)
    assert not seen.ok and seen.status in ("no_table", "empty_cloud") and seen.message


def test_bad_poses_and_frames():
    with pytest.raises(tableclear.UsageError, match="4x4"):
        tableclear.perceive(np.zeros((10, 3)), np.eye(3))
    skew = np.eye(4)
    skew[0, 1] = 0.5
    with pytest.raises(tableclear.UsageError, match="rotation"):
        tableclear.perceive(np.zeros((10, 3)), skew)
    with pytest.raises(tableclear.UsageError, match="frame"):
        tableclear.perceive(np.zeros((10, 3)), frame="robot")
    k = tableclear.Intrinsics(640, 480, 500.0, 500.0, 319.5, 239.5)
    with pytest.raises(tableclear.UsageError, match="480 x 640"):
        tableclear.Frame(np.zeros((10, 10)), k, np.eye(4))
    with pytest.raises(tableclear.UsageError):
        tableclear.Intrinsics(0, 480, 500.0, 500.0, 319.5, 239.5)


def test_every_exit_code_class_maps():
    for code, cls in [(30, tableclear.UsageError), (31, tableclear.FileNotFound),
                      (32, tableclear.MalformedFile), (33, tableclear.InvalidContent),
                      (34, tableclear.OutputError), (40, tableclear.InternalError)]:
        with pytest.raises(cls, match="boom") as e:
            tableclear._tableclear._raise_input_error(code, "boom")
        assert e.value.exit_code == code
    with pytest.raises(tableclear.Error) as e:
        tableclear._tableclear._raise_input_error(20, "limit")
    assert e.value.exit_code == 20


def test_bad_loop_options():
    o = tableclear.LoopOptions()
    o.max_iterations = 0
    with pytest.raises(tableclear.UsageError, match="max_iterations"):
        o.validate()
    with pytest.raises(tableclear.UsageError):
        tableclear.LoopOptions.for_scene(tableclear.load_scene(), strategy="greedy")


def test_issue32_options_are_settable_and_checked():
    s = tableclear.StateOptions()
    assert s.grasp_yaw_step_deg == 0.0 and not s.low_pushes  # docs/design.md's grasp and push
    s.grasp_yaw_step_deg = 120.0
    with pytest.raises(tableclear.UsageError, match="grasp_yaw_step_deg"):
        s.validate()
    o = tableclear.LoopOptions()
    assert o.grasp_yaw_step_deg == 15.0 and o.low_pushes and o.missed_push_fraction == 0.5
    o.missed_push_fraction = 2.0
    with pytest.raises(tableclear.UsageError, match="missed_push_fraction"):
        o.validate()
    s = tableclear.StateOptions()
    assert s.grasp_raise_step_m == 0.0
    s.grasp_raise_step_m = 0.5  # more than the finger's 4.5 cm closing region
    with pytest.raises(tableclear.UsageError, match="grasp_raise_step_m"):
        s.validate()
    o = tableclear.LoopOptions()
    assert o.grasp_raise_step_m == 0.0  # off: docs/loop.md#grasp-candidates says why
    assert o.grasp_rollouts and o.grasp_rollout_min_clearance_m == 0.001
    o.grasp_rollout_min_clearance_m = -1.0
    with pytest.raises(tableclear.UsageError, match="grasp_rollouts.min_clearance_m"):
        o.validate()
