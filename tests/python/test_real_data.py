"""Real captures from the repository's data/."""

import numpy as np
import pytest

import grasp
from pathlib import Path

from grasp.datasets import read_realsense_capture

DATA = Path(__file__).resolve().parents[2] / "data"
CAPTURES = ["red_mug", "mustard", "cheezit"]


def capture(name):
    frame, intr = read_realsense_capture(DATA / "captures" / "realsense_tabletop" / name)
    ref = intr["object_points"]
    p_g = ref[np.argmin(np.linalg.norm(ref - ref.mean(axis=0), axis=1))]
    return frame, intr, p_g


def test_realsense_capture_reads_as_a_sensor_frame():
    frame, intr, _ = capture("red_mug")
    assert frame.coords == grasp.Coords.SENSOR and frame.shape == (intr["height"], intr["width"])
    assert frame.rgb.dtype == np.uint8
    z = frame.xyz[..., 2]
    assert np.nanmax(z) < 1.0 and np.isnan(z).any()


@pytest.mark.parametrize("name", CAPTURES)
def test_preprocessing_finds_the_object_the_authors_segmented(name):
    frame, intr, p_g = capture(name)
    pre = grasp.Context().preprocess(frame, p_g)
    ref = intr["object_points"]
    assert np.linalg.norm(pre.object_mean - ref.mean(axis=0)) < 0.015
    assert 0.5 * len(ref) < pre.kept < 2.0 * len(ref)
    assert np.linalg.norm(pre.table_plane[:3]) == pytest.approx(1.0)


def test_orient_on_a_real_capture(trained):
    frame, _, p_g = capture("red_mug")
    r = trained.orient(frame, p_g)
    np.testing.assert_allclose(r.rotation.T @ r.rotation, np.eye(3), atol=1e-9)
    assert np.linalg.det(r.rotation) == pytest.approx(1.0)
    np.testing.assert_allclose(r.pose[:3, 3], r.demonstrated_position, atol=1e-9)
    paper = trained.orient(frame, p_g, paper_position=True)
    np.testing.assert_allclose(paper.pose[:3, 3], p_g, atol=1e-9)
    np.testing.assert_array_equal(paper.rotation, r.rotation)
    assert r.class_name in trained.class_names and r.kept_points > 1000


def test_compressed_pcd_is_refused_with_how_to_convert():
    with pytest.raises(grasp.CorruptFileError, match="binary_compressed"):
        grasp.read_pcd(str(DATA / "clouds" / "pcl" / "table_scene_mug_stereo_textured.pcd"), grasp.Coords.SENSOR)


@pytest.mark.parametrize("name", CAPTURES)
def test_a_base_frame_capture_orients_as_its_sensor_frame(trained, name):
    # The same real capture moved into its own table frame and given as base coordinates: the
    # camera centre is then recovered from the cloud's row and column planes (core/view.h), and
    # the canonical view — hence class, rotation and pose — is the sensor frame's.
    frame, _, p_g = capture(name)
    from_sensor = trained.orient(frame, p_g)
    w = np.asarray(trained.preprocess(frame, p_g).working_from_frame)
    moved = (frame.xyz.reshape(-1, 3).astype(np.float64) @ w[:3, :3].T + w[:3, 3]).reshape(frame.xyz.shape)
    base = grasp.Frame(np.ascontiguousarray(moved, dtype=np.float32), None, grasp.Coords.BASE)
    from_base = trained.orient(base, w[:3, :3] @ p_g + w[:3, 3])
    assert from_base.class_name == from_sensor.class_name
    assert abs(np.angle(np.exp(1j * (from_base.alpha_g - from_sensor.alpha_g)))) < 1e-3
    pose_in_base = w @ np.asarray(from_sensor.pose)
    assert np.allclose(np.asarray(from_base.pose), pose_in_base, atol=2e-3)
