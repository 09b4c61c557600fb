"""The camera a frame was taken with: grasp.measure_camera on real and simulated frames,
grasp.sim.camera_like, and the cameras datasets and models record."""

import math
from pathlib import Path

import numpy as np
import pytest

import grasp
from grasp.datasets import read_realsense_capture

DATA = Path(__file__).resolve().parents[2] / "data"
sim = pytest.importorskip("grasp.sim") if grasp.HAVE_SIM else None


def test_measured_camera_of_a_realsense_capture_is_its_intrinsics():
    frame, intr = read_realsense_capture(DATA / "captures" / "realsense_tabletop" / "mustard")
    g = grasp.measure_camera(frame)
    assert g.source == grasp.CameraSource.MEASURED
    assert (g.width, g.height) == (intr["width"], intr["height"])
    assert g.fx == pytest.approx(intr["fx"], rel=1e-3) and g.cy == pytest.approx(intr["cy"], abs=0.5)
    assert g.reprojection_rms < 0.05
    assert 0.25 < g.height_above_table < 0.35 and 20 < math.degrees(g.pitch) < 35
    np.testing.assert_allclose(g.camera_pose, np.eye(4), atol=1e-3)  # a sensor-frame capture


def test_a_camera_like_a_simulated_one_is_that_camera():
    truth = sim.Camera()
    truth.fx, truth.fy, truth.cx, truth.cy = 600.0, 600.0, 320.0, 240.0
    truth.pose = sim.look_at([0.2, 0.05, 0.40], [0.6, 0.0, 0.05])
    scene = sim.Scene()
    scene.camera = truth
    scene.set_object(sim.builtin("coffee_can"), x=0.6, y=0.0, theta=0.0)
    frame = sim.render(scene, seed=4).frame
    g = grasp.measure_camera(frame)
    assert g.fx == pytest.approx(600, rel=0.01) and g.cx == pytest.approx(320, abs=6)
    assert g.height_above_table == pytest.approx(0.40, abs=0.01)
    pitch = math.asin(-truth.pose[2, 2])
    assert g.pitch == pytest.approx(pitch, abs=math.radians(1))
    like = sim.camera_like(frame)
    assert like.pose[2, 3] == pytest.approx(0.40, abs=0.01)
    assert math.asin(-like.pose[2, 2]) == pytest.approx(pitch, abs=math.radians(1))
    # Its distance along the table from the object stays (it looks along +x: the truth's
    # lateral offset becomes distance), to the visible surface's offset from the can's axis.
    assert np.hypot(*(like.pose[:2, 3] - [0.6, 0.0])) == pytest.approx(np.hypot(*(truth.pose[:2, 3] - [0.6, 0.0])), abs=0.05)
    assert sim.camera_like(g).fx == like.fx  # from the geometry as from the frame


def test_datasets_and_models_record_their_camera(tmp_path):
    camera = sim.Camera()
    camera.baseline = 0.05  # a near camera: a short baseline keeps the object in the matcher's range
    camera.pose = sim.look_at([0.25, 0.0, 0.45], [0.6, 0.0, 0.05])
    ds = grasp.Dataset()
    sim.generate_training_set(ds, [sim.builtin("mug"), sim.builtin("coffee_can")], views=4, demo_stride=2,
                              demo_scale=0.05, camera=camera)
    assert ds.camera.source == grasp.CameraSource.GIVEN
    assert ds.camera.height_above_table == pytest.approx(0.45)
    ds.save(str(tmp_path / "ds"))
    back = grasp.Dataset.load(str(tmp_path / "ds"))
    assert back.camera.pitch == ds.camera.pitch
    ctx = grasp.Context()
    ctx.train(back)
    assert ctx.training_camera.source == grasp.CameraSource.GIVEN
    ctx.save(str(tmp_path / "m.grasp"))
    other = grasp.Context()
    other.load(str(tmp_path / "m.grasp"))
    np.testing.assert_array_equal(other.training_camera.camera_in_object, ctx.training_camera.camera_in_object)
    bad = back.camera
    bad.fx = -1.0
    with pytest.raises(grasp.InvalidArgumentError, match="fx"):
        back.camera = bad
    with pytest.raises(grasp.NotTrainedError):
        grasp.Context().training_camera
