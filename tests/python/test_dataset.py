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


def test_a_view_without_its_object_fails_training_or_is_left_out_when_asked():
    import grasp.synthetic as gs
    from conftest import CAMERA, train_options
    ds = gs.training_set(views=6, demo_views=6, camera=CAMERA)
    n = ds.view_count
    v, u = np.mgrid[0:120, 0:160]
    table = np.zeros((120, 160, 3), np.float32)  # a bare table: the camera missed the object
    table[..., 0] = 0.4 + 0.002 * v
    table[..., 1] = -0.16 + 0.002 * u
    ds.add_view("mug", 0.1, grasp.Frame(table))
    ctx = grasp.Context(seed=3)
    options = train_options()
    assert options.skip_unusable_views is False
    with pytest.raises(grasp.NoObjectError, match=f"view {n} \\(class \"mug\""):
        ctx.train(ds, options)
    options.skip_unusable_views = True
    report = ctx.train(ds, options)
    assert report.views == n and [v for v, _ in report.skipped_views] == [n]
    assert f"view {n} (class \"mug\"" in report.skipped_views[0][1]
    with pytest.raises(grasp.InvalidArgumentError, match="skip_unusable_views is for training"):
        ctx.cross_validate(ds, options)


def test_the_options_of_issue_34_train_and_are_checked():
    """Layer 1's metric-size block and the concavity cut: off by default, trained with, refused
    out of range."""
    import grasp.synthetic as gs
    from conftest import CAMERA, train_options
    ds = gs.training_set(views=6, demo_views=6, camera=CAMERA)
    options = train_options()
    assert options.size_weight == 0.0 and options.preprocess.concavity_angle == 0.0
    options.size_weight = 10.0
    options.preprocess.concavity_angle = grasp.CLUTTER_CONCAVITY_ANGLE
    ctx = grasp.Context(seed=3)
    report = ctx.train(ds, options)
    assert report.views == ds.view_count
    frame = ds.view(0).frame
    r = ctx.orient(frame, ctx.preprocess(frame).object_mean)
    assert r.class_name in ds.class_names
    options.size_weight = -1.0
    with pytest.raises(grasp.InvalidArgumentError, match="size_weight"):
        grasp.Context(seed=3).train(ds, options)
    options.size_weight = 0.0
    options.preprocess.normal_radius = 0
    with pytest.raises(grasp.InvalidArgumentError, match="normal_radius"):
        grasp.Context(seed=3).train(ds, options)


def test_a_teaching_session_writes_every_step_and_holds_its_folder(tmp_path):
    """grasp.TeachSession: each view and demonstration is in the folder as soon as it is
    recorded; undo walks back; the folder is locked while the session is open and continued
    when reopened."""
    import conftest
    folder = str(tmp_path / "taught")
    xyz, p_g = conftest.scene("mug", theta=0.0)
    pose = np.eye(4)
    pose[:3, :3] = [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]  # straight down, closing along y
    pose[:3, 3] = [p_g[0], p_g[1], p_g[2] + 0.05]
    with grasp.TeachSession(folder) as t:
        with pytest.raises(grasp.InvalidArgumentError):
            t.add_demonstration(pose)  # no view yet
        assert t.add_view("mug", 0.0, xyz) == 0
        for k in range(3):
            moved = pose.copy()
            moved[0, 3] += 0.01 * k
            assert t.add_demonstration(moved) == k
        assert grasp.Dataset.load(folder).demonstration_count == 3  # on disk already
        with pytest.raises(grasp.GraspIOError, match="being taught"):
            grasp.TeachSession(folder)
        with pytest.raises(grasp.GraspIOError, match="being taught"):
            t.dataset.save(folder)
        assert t.undo() == "demonstration"
        assert t.demonstrations_per_view == [2]
    with grasp.TeachSession(folder) as t:  # continued
        assert t.dataset.demonstration_count == 2
        assert t.add_view("box", 0.5, conftest.scene("box", theta=0.5)[0]) == 1
        assert t.undo() == "view"
        assert t.undo() == "demonstration"
    t.close()
    with pytest.raises(grasp.InvalidArgumentError, match="closed"):
        t.undo()
    ds = grasp.Dataset.load(folder)
    assert (ds.view_count, ds.demonstration_count, ds.class_names) == (1, 1, ["mug"])


def test_the_fit_check_judges_a_placed_hand(trained):
    """Context.fit_check: the hand over the mug fits with a wide opening, not with a narrow one;
    far from it there is no object."""
    import conftest
    xyz, p_g = conftest.scene("mug", theta=0.0)
    pose = np.eye(4)
    pose[:3, :3] = [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]
    pose[:3, 3] = [p_g[0], p_g[1], p_g[2] + 0.03]
    wide = trained.fit_check(xyz, pose, grasp.HandFit(max_aperture=0.15))
    assert wide["touches"] and wide["fits"] and 0 < wide["width"] < 0.15, wide
    narrow = trained.fit_check(xyz, pose, grasp.HandFit(max_aperture=0.02))
    assert narrow["touches"] and not narrow["fits"], narrow
    with pytest.raises(grasp.InvalidArgumentError):
        trained.fit_check(xyz, pose, grasp.HandFit())  # the hand off
    far = pose.copy()
    far[:3, 3] += [0.0, 0.5, 0.0]
    with pytest.raises(grasp.NoObjectError):
        trained.fit_check(xyz, far, grasp.HandFit(max_aperture=0.15))
