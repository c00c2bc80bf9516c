"""Hand-eye calibration through Python on the simulated views of `tableclear calibrate
simulate`: the camera pose within 5 mm and 0.5 degrees of the truth, and the CLI's answer."""

import json

import numpy as np
import pytest

import tableclear


def pose_of(doc):
    x, y, z, w = doc["quaternion_xyzw"]
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    t = np.eye(4)
    t[:3, :3] = r
    t[:3, 3] = doc["xyz"]
    return t


def angle_deg(a, b):
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


@pytest.fixture(scope="module")
def views(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("he")
    cli("calibrate", "simulate", "--out", out, "--seed", "2")
    return out


def test_hand_eye_from_python_recovers_the_camera(views, cli):
    with open(views / "poses.json") as f:
        poses = json.load(f)["poses"]
    with open(views / "intrinsics.json") as f:
        k = json.load(f)
    images = [tableclear.read_image(str(views / p["image"])) for p in poses]
    tools = [np.array(p["matrix"]) if "matrix" in p else pose_of(p) for p in poses]
    intrinsics = tableclear.Intrinsics(images[0].shape[1], images[0].shape[0], k["fx"], k["fy"],
                                       k["cx"], k["cy"])
    r = tableclear.calibrate_hand_eye(images, tools, intrinsics, board=(7, 6), square_m=0.025)
    with open(views / "true_camera_pose.json") as f:
        truth = pose_of(json.load(f))
    assert np.linalg.norm(r.camera_pose[:3, 3] - truth[:3, 3]) < 0.005
    assert angle_deg(r.camera_pose, truth) < 0.5
    assert len(r.used) >= 10 and r.reprojection_rms_px < 1.0
    # The CLI on the same files gives the same pose.
    out = views / "camera_pose.json"
    cli("calibrate", "hand-eye", "--images", views, "--poses", views / "poses.json",
        "--intrinsics", views / "intrinsics.json", "--out", out)
    with open(out) as f:
        cli_pose = pose_of(json.load(f))
    assert np.linalg.norm(cli_pose[:3, 3] - r.camera_pose[:3, 3]) < 1e-6
    # The calibrated pose perceives the table where it is.
    scene = tableclear.load_scene()
    frame = tableclear.render_depth(scene, seed=1)
    seen = tableclear.perceive(frame.points(), r.camera_pose)
    assert abs(seen.table.d) < 0.005 and seen.table.normal[2] > 0.999


def test_hand_eye_refuses_too_few_views(views):
    with open(views / "poses.json") as f:
        poses = json.load(f)["poses"][:2]
    images = [tableclear.read_image(str(views / p["image"])) for p in poses]
    tools = [np.array(p["matrix"]) if "matrix" in p else pose_of(p) for p in poses]
    k = tableclear.Intrinsics(images[0].shape[1], images[0].shape[0], 500.0, 500.0,
                              (images[0].shape[1] - 1) / 2, (images[0].shape[0] - 1) / 2)
    with pytest.raises(tableclear.InvalidContent) as e:
        tableclear.calibrate_hand_eye(images, tools, k)
    assert e.value.exit_code == 33
    with pytest.raises(tableclear.UsageError, match="uint8"):
        tableclear.calibrate_hand_eye([np.zeros((4, 4, 2))], tools[:1], k)
