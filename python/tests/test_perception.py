"""perceive() through Python: the real captures of data/captures, the virtual camera, options."""

import threading

import numpy as np
import pytest

import tableclear
from conftest import read_json, timing_free

MUG = "captures/table_scene_mug_stereo_textured.pcd"


def test_version_is_the_projects():
    assert tableclear.__version__.count(".") == 2


def test_read_cloud_gives_an_organised_cloud_with_colour(data_dir):
    points, colors = tableclear.read_cloud(str(data_dir / MUG))
    assert points.dtype == np.float32
    assert points.ndim == 3 and points.shape[2] == 3
    assert colors is not None and colors.shape == points.shape and colors.dtype == np.uint8
    assert np.isfinite(points).all(axis=2).sum() > 100000


def test_perceive_the_mug_capture_equals_the_cli(data_dir, cli, tmp_path):
    path = str(data_dir / MUG)
    points, colors = tableclear.read_cloud(path)
    seen = tableclear.perceive(points, colors=colors, frame="table", source=path)
    assert seen.ok and seen.status == "ok"
    assert len(seen.objects) == 1
    mug = seen.objects[0]
    lo = np.minimum(mug.top_points.min(axis=0), mug.footprint.min(axis=0))
    hi = np.maximum(mug.top_points.max(axis=0), mug.footprint.max(axis=0))
    size = hi - lo
    assert 0.06 < size[0] < 0.16 and 0.05 < size[1] < 0.14 and 0.06 < size[2] < 0.14
    assert mug.points == len(mug.top_points)
    # The same document as `tableclear perceive --camera-frame --json`, wall times aside.
    out = tmp_path / "objects.json"
    cli("perceive", path, "--camera-frame", "--json", out, "--quiet")
    assert timing_free(seen.document) == timing_free(read_json(out))


def test_perceive_the_second_capture_finds_two_objects(data_dir):
    points, colors = tableclear.read_cloud(str(data_dir / "captures/frame_20121214T142255.814212.pcd"))
    seen = tableclear.perceive(points, colors=colors, frame="table")
    assert len(seen.objects) == 2


def test_perceive_a_rendered_frame_with_its_camera_pose():
    scene = tableclear.load_scene()
    frame = tableclear.render_depth(scene, seed=3)
    assert frame.depth.shape == (frame.intrinsics.height, frame.intrinsics.width)
    seen = tableclear.perceive(frame.points(), frame.camera_pose, colors=frame.rgb)
    assert abs(seen.table.normal[2] - 1.0) < 0.01 and abs(seen.table.d) < 0.01
    assert 5 <= len(seen.objects) <= 8
    # Flattened to N x 3 the cloud is unorganised: perception still finds the table.
    flat = tableclear.perceive(frame.points().reshape(-1, 3), frame.camera_pose)
    assert flat.ok


def test_options_by_name_and_validation():
    o = tableclear.PerceptionOptions(voxel_resolution_m=0.008, crop_min=[-1, -1, -0.1])
    assert o.voxel_resolution_m == 0.008
    assert list(o.crop_min) == [-1, -1, -0.1]
    assert tableclear.PerceptionOptions().decimation == 2
    assert "merge_overlap_fraction" in tableclear.PerceptionOptions.names()
    with pytest.raises(tableclear.UsageError) as e:
        tableclear.PerceptionOptions(no_such_option=1)
    assert e.value.exit_code == 30 and "no_such_option" in str(e.value)
    bad = tableclear.PerceptionOptions()
    bad.voxel_resolution_m = -1.0
    with pytest.raises(tableclear.UsageError, match="voxel_resolution_m"):
        bad.validate()
    with pytest.raises(AttributeError):
        bad.no_such_field = 3


def test_perceive_releases_the_gil(data_dir):
    points, colors = tableclear.read_cloud(str(data_dir / MUG))
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = len(ticks)
        tableclear.perceive(points, colors=colors, frame="table")
        during = len(ticks) - before
    finally:
        stop.set()
        counter.join()
    # With the GIL held for the whole call (hundreds of ms) the counter could not run at all.
    assert during > 100
