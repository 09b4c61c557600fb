"""Dataset records, read-back and folders."""

import numpy as np
import pytest

import grasp
import grasp.synthetic as gs


def small():
    ds = grasp.Dataset()
    xyz = np.random.default_rng(2).random((5, 6, 3)).astype(np.float32)
    assert ds.add_view("mug", 7.0, xyz) == 0
    pose = gs.side_grasp(gs.shapes()["mug"], 0.3, 0.05, 0.04)
    assert ds.add_demonstration("mug", 0.5, pose) == 0
    idx = ds.add_demonstrations("can", 0.0, np.stack([pose, pose]), grasp.DemoReference.MEAN, [0.6, 0, 0.05])
    assert idx.tolist() == [1, 2] and idx.dtype == np.uint32
    return ds, xyz, pose


def test_records_read_back():
    ds, xyz, pose = small()
    assert (ds.class_count, ds.view_count, ds.demonstration_count) == (2, 1, 3)
    assert ds.class_names == ["mug", "can"] and ds.class_id("can") == 1
    v = ds.view(0)
    assert v.class_name == "mug" and v.alpha == pytest.approx(7.0 - 2 * np.pi)
    np.testing.assert_array_equal(v.frame.xyz, xyz)
    d = ds.demonstration(2)
    assert d.class_name == "can" and d.reference == grasp.DemoReference.MEAN
    np.testing.assert_allclose(d.pose, pose)
    np.testing.assert_allclose(d.object_mean, [0.6, 0, 0.05])
    np.testing.assert_allclose(ds.demonstration_poses()[0], pose)
    ids, alphas = ds.view_labels()
    assert ids.tolist() == [0] and alphas[0] == pytest.approx(v.alpha)
    with pytest.raises(IndexError):
        ds.view(1)
    with pytest.raises(KeyError):
        ds.class_id("drill")


def test_an_invalid_pose_in_a_batch_leaves_the_dataset_unchanged():
    ds, _, pose = small()
    bad = pose.copy()
    bad[0, 0] = 2.0
    with pytest.raises(grasp.InvalidArgumentError, match=r"poses\[1\]"):
        ds.add_demonstrations("mug", 0.0, np.stack([pose, bad]))
    assert ds.demonstration_count == 3


def test_folder_round_trip(tmp_path):
    ds, xyz, pose = small()
    ds.save(str(tmp_path / "ds"))
    back = grasp.Dataset.load(str(tmp_path / "ds"))
    assert back.class_names == ds.class_names and back.demonstration_count == 3
    np.testing.assert_array_equal(back.view(0).frame.xyz, xyz)
    np.testing.assert_allclose(back.demonstration(0).pose, pose)
    with pytest.raises(grasp.GraspIOError):
        grasp.Dataset.load(str(tmp_path / "nothing"))
