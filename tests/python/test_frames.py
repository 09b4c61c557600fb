"""Frames over numpy arrays: no copies where layouts match, TypeError where they do not."""

import numpy as np
import pytest

import grasp
from conftest import scene


def xyz_array(h=6, w=8):
    return np.zeros((h, w, 3), np.float32)


def test_frame_uses_the_given_arrays_without_copying():
    xyz = xyz_array()
    rgb = np.zeros((6, 8, 3), np.uint8)
    f = grasp.Frame(xyz, rgb)
    assert f.xyz is xyz and f.rgb is rgb
    assert f.xyz.__array_interface__["data"][0] == xyz.__array_interface__["data"][0]
    assert (f.width, f.height, f.shape) == (8, 6, (6, 8))


def test_a_crop_of_a_larger_capture_is_used_in_place():
    big = np.zeros((20, 30, 3), np.float32)
    crop = big[2:12, 5:25]
    f = grasp.Frame(crop)
    assert np.shares_memory(f.xyz, big) and f.shape == (10, 20)


def test_calls_read_the_frame_memory_at_call_time(trained):
    xyz, p = scene()
    frame = grasp.Frame(xyz)
    assert trained.preprocess(frame, p).kept > 100
    xyz[:] = np.nan  # the Frame sees the change: it holds no copy
    with pytest.raises(grasp.NoObjectError):
        trained.preprocess(frame, p)


@pytest.mark.parametrize("bad, words", [
    (np.zeros((6, 8, 3), np.float64), "dtype float32"),
    (np.zeros((6, 8, 3), np.float32).astype(">f4"), "dtype float32"),
    (np.zeros((6, 8, 4), np.float32), "shape (height, width, 3)"),
    (np.zeros((6, 8), np.float32), "shape (height, width, 3)"),
    (np.zeros((6, 16, 3), np.float32)[:, ::2], "packed pixels"),
    (np.asfortranarray(np.zeros((6, 8, 3), np.float32)), "packed pixels"),
    (np.zeros((6, 8, 3), np.float32)[::-1], "increasing memory order"),
])
def test_wrong_layouts_raise_type_error_saying_what_and_how_to_fix(bad, words):
    with pytest.raises(TypeError) as e:
        grasp.Frame(bad)
    assert words in str(e.value)
    assert "ascontiguousarray" in str(e.value)


def test_wrong_rgb_and_non_arrays_raise_type_error():
    with pytest.raises(TypeError, match="rgb must have dtype uint8"):
        grasp.Frame(xyz_array(), np.zeros((6, 8, 3), np.float32))
    with pytest.raises(TypeError, match="rgb has 5 × 8 pixels but xyz has 6 × 8"):
        grasp.Frame(xyz_array(), np.zeros((5, 8, 3), np.uint8))
    with pytest.raises(TypeError, match="numpy.ndarray"):
        grasp.Frame([[[0.0, 0.0, 0.0]]])
    ctx = grasp.Context()
    with pytest.raises(TypeError, match="grasp.Frame"):
        ctx.preprocess("not a frame")
    with pytest.raises(TypeError, match="dtype float32"):
        ctx.preprocess(np.zeros((6, 8, 3)))


def test_frame_side_limit_is_an_invalid_argument():
    big = np.lib.stride_tricks.as_strided(np.zeros(3, np.float32), (1, 9000, 3), (0, 12, 4))
    with pytest.raises(grasp.InvalidArgumentError, match="8192"):
        grasp.Frame(big)


def test_dataset_views_are_read_only_views_of_the_dataset_storage():
    ds = grasp.Dataset()
    xyz = np.random.default_rng(0).random((4, 5, 3)).astype(np.float32)
    ds.add_view("a", 0.5, grasp.Frame(xyz, np.full((4, 5, 3), 7, np.uint8)))
    v1, v2 = ds.view(0), ds.view(0)
    assert np.shares_memory(v1.frame.xyz, v2.frame.xyz)      # the dataset's own pixels, twice
    assert not np.shares_memory(v1.frame.xyz, xyz)           # add_view copied them, as documented
    assert not v1.frame.xyz.flags.writeable
    np.testing.assert_array_equal(v1.frame.xyz, xyz)
    assert (v1.frame.rgb == 7).all()
    xyz_view = v1.frame.xyz
    del ds, v1, v2  # the arrays keep the dataset alive
    assert xyz_view.sum() == pytest.approx(float(xyz.sum()))


def test_result_arrays_are_owned_by_the_result_not_copied_each_access(trained):
    xyz, p = scene()
    r = trained.preprocess(xyz, p)
    assert r.mask is r.mask and r.points is r.points
    assert r.mask.dtype == np.bool_ and r.mask.shape == xyz.shape[:2]
    assert r.points.dtype == np.float32 and r.points.shape == (r.kept, 3)
    assert int(r.mask.sum()) == r.kept
    np.testing.assert_allclose(r.points, xyz.reshape(-1, 3)[r.pixels], rtol=0, atol=0)


def test_pcd_round_trip_owns_its_pixels(tmp_path):
    xyz = np.random.default_rng(1).random((3, 4, 3)).astype(np.float32)
    xyz[0, 0] = np.nan
    rgb = np.arange(36, dtype=np.uint8).reshape(3, 4, 3)
    grasp.write_pcd(grasp.Frame(xyz, rgb), str(tmp_path / "f.pcd"))
    back = grasp.read_pcd(str(tmp_path / "f.pcd"))
    np.testing.assert_array_equal(back.xyz, xyz)
    np.testing.assert_array_equal(back.rgb, rgb)
    assert back.xyz.flags.writeable and back.coords == grasp.Coords.BASE
    with pytest.raises(grasp.GraspIOError):
        grasp.read_pcd(str(tmp_path / "missing.pcd"))


def test_an_object_cut_by_the_image_border_is_reported_truncated(trained):
    xyz, p = scene()
    whole = trained.orient(grasp.Frame(xyz), p)
    assert not whole.truncated and whole.border_fraction == 0.0
    pre = trained.preprocess(grasp.Frame(xyz), p)
    u_mid = int(pre.bbox[0] + pre.bbox[2]) // 2
    cut = grasp.Frame(xyz[:, :u_mid + 1])  # a view in place, the object's right half outside
    r = trained.orient(cut, p)
    pc = trained.preprocess(cut, p)
    assert r.truncated and pc.truncated and pc.bbox[2] == u_mid
    w, h = pc.bbox[2] - pc.bbox[0] + 1, pc.bbox[3] - pc.bbox[1] + 1
    assert r.border_fraction == pytest.approx(h / (2 * (w + h))) == pc.border_fraction


def test_a_sliver_is_no_object_and_the_limits_are_options(trained):
    xyz, _ = scene()
    flat = np.full((120, 160, 3), np.nan, np.float32)
    v, u = np.mgrid[0:120, 0:160]
    flat[..., 0] = 0.4 + 0.002 * v
    flat[..., 1] = -0.16 + 0.002 * u
    flat[..., 2] = np.where((abs(v - 60) < 8) & (abs(u - 80) < 20), 0.015, 0.0)  # 1.5 cm high
    p = np.array([0.52, 0.0, 0.015])
    with pytest.raises(grasp.NoObjectError, match="too small"):
        trained.orient(grasp.Frame(flat), p)
    o = grasp.PreprocessOptions()
    assert (o.min_object_height, o.min_object_pixels) == (0.025, 8)
    o.min_object_height = 0.01
    assert trained.preprocess(grasp.Frame(flat), p, o).kept > 100


@pytest.mark.parametrize("shape", [(0, 0, 3), (0, 5, 3), (4, 0, 3)])
def test_an_empty_frame_is_a_size_error_not_a_stride_error(shape):
    with pytest.raises(grasp.InvalidArgumentError, match="outside 1..8192"):
        grasp.Frame(np.zeros(shape, np.float32))
