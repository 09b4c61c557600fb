"""The bindings and the C ABI (libgrasp.so.1 through ctypes) give identical results on the same
inputs: same dataset, same options, same seed → same model, same orient and cross-validation."""

import ctypes as C
import os
from pathlib import Path

import numpy as np
import pytest

import grasp
from conftest import OPTIONS_GRID, scene

REPO = Path(__file__).resolve().parents[2]


def find_library():
    env = os.environ.get("GRASP_LIBRARY")
    if env:
        return env
    for candidate in (REPO / "build" / "src" / "libgrasp.so.1",):
        if candidate.exists():
            return str(candidate)
    return None


LIB_PATH = find_library()
pytestmark = pytest.mark.skipif(LIB_PATH is None and not os.environ.get("GRASP_EXPECT_INSTALLED"),
                                reason="libgrasp.so.1 not built (set GRASP_LIBRARY)")


class Frame(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("width", C.c_uint32), ("height", C.c_uint32),
                ("coords", C.c_uint32), ("xyz", C.c_void_p), ("xyz_stride", C.c_size_t),
                ("rgb", C.c_void_p), ("rgb_stride", C.c_size_t)]


class Demonstration(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("reference", C.c_uint32), ("class_name", C.c_char_p),
                ("alpha", C.c_double), ("pose", C.c_double * 16), ("object_mean", C.c_double * 3)]


class TrainOptions(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("grid_size", C.c_uint32), ("preprocess", C.c_void_p),
                ("svm_select", C.c_uint32), ("svm_folds", C.c_uint32), ("svm_degree", C.c_uint32),
                ("rotation_candidates", C.c_uint32), ("svm_c", C.c_double), ("svm_coef0", C.c_double),
                ("svm_gamma", C.c_double), ("normalize_moments", C.c_uint32), ("rotation_method", C.c_uint32)]


class OrientResult(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("class_id", C.c_uint32), ("class_name", C.c_char_p),
                ("confidence", C.c_double), ("votes", C.c_uint32), ("candidate_count", C.c_uint32),
                ("candidate_view", C.c_uint32 * 16), ("candidate_normal_angle", C.c_double * 16),
                ("candidate_score", C.c_double * 16), ("rotation_view", C.c_uint32),
                ("demonstration", C.c_uint32), ("alpha_g", C.c_double), ("view_alpha", C.c_double),
                ("alpha_t", C.c_double), ("demonstration_distance", C.c_double),
                ("projected_point", C.c_double * 3), ("object_mean", C.c_double * 3),
                ("rotation", C.c_double * 9), ("pose", C.c_double * 16), ("kept_points", C.c_uint32),
                ("reserved0", C.c_uint32), ("ns", C.c_uint64 * 5), ("ik_status", C.c_int32),
                ("dof", C.c_uint32), ("q", C.c_double * 16), ("ns_ik", C.c_uint64),
                ("grasp_point", C.c_double * 3), ("demonstrated_position", C.c_double * 3)]


class OrientOptions(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("ik_seed_count", C.c_uint32), ("arm", C.c_void_p),
                ("ik_seed", C.c_void_p), ("paper_position", C.c_uint32), ("reserved0", C.c_uint32)]


class OrientOptions3(C.Structure):  # API minor 3: the fit check's hand appended
    _fields_ = OrientOptions._fields_ + [
        ("hand_aperture", C.c_double), ("hand_finger_length", C.c_double), ("hand_finger_width", C.c_double),
        ("hand_palm_width", C.c_double), ("hand_friction", C.c_double), ("fit_candidates", C.c_uint32),
        ("reserved1", C.c_uint32)]


class OrientResult3(C.Structure):
    _fields_ = OrientResult._fields_ + [("fit_tried", C.c_uint32), ("fits", C.c_uint32), ("fit_width", C.c_double),
                                        ("fit_shift", C.c_double)]


class OrientResult4(C.Structure):  # API minor 4: fit_yaw appended
    _fields_ = OrientResult3._fields_ + [("fit_yaw", C.c_double)]


class CvResult(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("folds", C.c_uint32), ("views", C.c_uint32),
                ("svm_degree", C.c_uint32), ("svm_c", C.c_double), ("svm_coef0", C.c_double),
                ("svm_gamma", C.c_double), ("accuracy", C.c_double)]


@pytest.fixture(scope="module")
def lib():
    assert LIB_PATH, "GRASP_LIBRARY must name libgrasp.so.1"
    lib = C.CDLL(LIB_PATH)
    lib.grasp_error_message.restype = C.c_char_p
    assert C.sizeof(Frame) == 48 and C.sizeof(Demonstration) == 176
    assert C.sizeof(TrainOptions) == 64 and C.sizeof(OrientResult) == 880 and C.sizeof(OrientOptions) == 32 and C.sizeof(CvResult) == 48
    assert C.sizeof(OrientOptions3) == 80 and C.sizeof(OrientResult3) == 904 and C.sizeof(OrientResult4) == 912
    return lib


def check(lib, status):
    assert status == 0, lib.grasp_error_message().decode()


def c_frame(xyz):
    f = Frame(C.sizeof(Frame), xyz.shape[1], xyz.shape[0], 0, xyz.ctypes.data, xyz.strides[0], None, 0)
    return f


def c_options(lib):
    o = TrainOptions()
    check(lib, lib.grasp_train_options_init(C.byref(o), C.sizeof(o)))
    o.grid_size = OPTIONS_GRID
    return o


@pytest.fixture(scope="module")
def c_context(lib, dataset):
    """A C context trained on the Python dataset's records, read back through the bindings."""
    ds = C.c_void_p()
    check(lib, lib.grasp_dataset_create(C.byref(ds)))
    keep = []
    for i in range(dataset.view_count):
        v = dataset.view(i)
        xyz = v.frame.xyz
        keep.append(xyz)
        f = c_frame(xyz)
        check(lib, lib.grasp_dataset_add_view(ds, v.class_name.encode(), C.c_double(v.alpha), C.byref(f), None))
    for k in range(dataset.demonstration_count):
        d = dataset.demonstration(k)
        demo = Demonstration()
        check(lib, lib.grasp_demonstration_init(C.byref(demo), C.sizeof(demo)))
        demo.class_name = d.class_name.encode()
        demo.alpha = d.alpha
        demo.reference = int(d.reference.value)
        demo.pose[:] = list(np.asarray(d.pose).reshape(-1))
        check(lib, lib.grasp_dataset_add_demonstration(ds, C.byref(demo), None))
    ctx = C.c_void_p()
    check(lib, lib.grasp_ctx_create(C.byref(ctx), 1001, None))  # seed 1, as grasp.Context()
    opts = c_options(lib)
    check(lib, lib.grasp_train(ctx, ds, C.byref(opts), None, None))
    yield ctx, ds
    lib.grasp_ctx_destroy(ctx)
    lib.grasp_dataset_destroy(ds)


@pytest.fixture(scope="module")
def py_context(dataset):
    ctx = grasp.Context(seed=1)
    ctx.train(dataset, grasp.TrainOptions(grid_size=OPTIONS_GRID))
    return ctx


@pytest.mark.parametrize("name, theta", [("mug", 0.4), ("box", 2.0), ("ell", 3.3), ("can", 5.0)])
def test_orient_is_identical(lib, c_context, py_context, name, theta):
    xyz, p = scene(name, theta=theta, seed=int(theta * 10))
    r = py_context.orient(grasp.Frame(xyz), p)
    out = OrientResult()
    out.struct_size = C.sizeof(out)
    gp = (C.c_double * 3)(*p)
    check(lib, lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), gp, None, C.byref(out)))
    assert r.class_id == out.class_id and r.class_name == out.class_name.decode()
    assert r.confidence == out.confidence and r.votes == out.votes
    assert r.alpha_g == out.alpha_g and r.view_alpha == out.view_alpha and r.alpha_t == out.alpha_t
    assert r.rotation_view == out.rotation_view and r.demonstration == out.demonstration
    assert r.kept_points == out.kept_points
    n = out.candidate_count
    assert r.candidate_views.tolist() == list(out.candidate_view[:n])
    assert r.candidate_normal_angles.tolist() == list(out.candidate_normal_angle[:n])
    assert r.candidate_scores.tolist() == list(out.candidate_score[:n])
    np.testing.assert_array_equal(r.demonstrated_position, np.array(out.demonstrated_position[:]))
    np.testing.assert_array_equal(r.pose, np.array(out.pose[:]).reshape(4, 4))
    np.testing.assert_array_equal(r.rotation, np.array(out.rotation[:]).reshape(3, 3))
    np.testing.assert_array_equal(r.object_mean, np.array(out.object_mean[:]))
    np.testing.assert_array_equal(r.projected_point, np.array(out.projected_point[:]))
    assert r.demonstration_distance == out.demonstration_distance


def test_cross_validation_is_identical(lib, c_context, dataset):
    n = dataset.view_count
    pred = (C.c_uint32 * n)()
    conf = (C.c_double * n)()
    alpha = (C.c_double * n)()
    out = CvResult()
    out.struct_size = C.sizeof(out)
    ctx = C.c_void_p()
    check(lib, lib.grasp_ctx_create(C.byref(ctx), 1001, None))
    opts = c_options(lib)
    try:
        check(lib, lib.grasp_cross_validate(ctx, c_context[1], C.byref(opts), 4, pred, conf, alpha,
                                            C.byref(out), None, None))
    finally:
        lib.grasp_ctx_destroy(ctx)
    cv = grasp.Context(seed=1).cross_validate(dataset, grasp.TrainOptions(grid_size=OPTIONS_GRID), folds=4)
    assert cv.folds == out.folds == 4 and cv.accuracy == out.accuracy
    assert cv.predicted_class.tolist() == list(pred)
    assert cv.confidence.tolist() == list(conf)
    assert cv.estimated_alpha.tolist() == list(alpha)
    assert (cv.params.degree, cv.params.c, cv.params.coef0, cv.params.gamma) == \
        (out.svm_degree, out.svm_c, out.svm_coef0, out.svm_gamma)


def test_model_files_are_interchangeable(lib, c_context, py_context, tmp_path):
    path = str(tmp_path / "c.model")
    check(lib, lib.grasp_model_save(c_context[0], path.encode()))
    loaded = grasp.Context(seed=1)
    loaded.load(path)
    xyz, p = scene("mug", theta=0.9)
    np.testing.assert_array_equal(loaded.orient(xyz, p).pose, py_context.orient(xyz, p).pose)
    info = loaded.model_info()
    assert info.classes == 4 and info.grid_size == OPTIONS_GRID and info.class_names == py_context.class_names


def test_orient_with_an_arm_gives_the_same_joints(lib, c_context, py_context):
    arm = C.c_void_p()
    check(lib, lib.grasp_arm_open(b"arm_dh", b'{"preset": "wam7"}', C.byref(arm)))
    try:
        xyz, p = scene("box", theta=0.8)
        opts = OrientOptions(C.sizeof(OrientOptions), 0, arm, None, 0, 0)
        out = OrientResult()
        out.struct_size = C.sizeof(out)
        check(lib, lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), (C.c_double * 3)(*p),
                                    C.byref(opts), C.byref(out)))
    finally:
        lib.grasp_arm_close(arm)
    r = py_context.orient(xyz, p, arm=grasp.Arm.open("arm_dh", {"preset": "wam7"}))
    assert out.dof == 7 and r.reachable == (out.ik_status == 0)
    if r.reachable:
        assert r.q.tolist() == list(out.q[:7])


def test_paper_position_is_identical(lib, c_context, py_context):
    xyz, p = scene("ell", theta=2.2)
    opts = OrientOptions(C.sizeof(OrientOptions), 0, None, None, 1, 0)
    out = OrientResult()
    out.struct_size = C.sizeof(out)
    check(lib, lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), (C.c_double * 3)(*p), C.byref(opts), C.byref(out)))
    r = py_context.orient(xyz, p, paper_position=True)
    np.testing.assert_array_equal(r.pose, np.array(out.pose[:]).reshape(4, 4))
    np.testing.assert_allclose(r.pose[:3, 3], p, atol=1e-12)


def test_the_fit_check_is_identical(lib, c_context, py_context):
    """The hand's fields through the C ABI (API minor 3) and HandFit in Python choose the same
    demonstration; a first-version result (880 bytes) is still filled without them."""
    xyz, p = scene("box", theta=0.4)
    hand = grasp.HandFit(max_aperture=0.15, friction=0.5, candidates=16)  # the defaults otherwise
    # Zero in C means the same defaults.
    opts = OrientOptions3(C.sizeof(OrientOptions3), 0, None, None, 0, 0, 0.15, 0.0, 0.0, 0.0, 0.5, 16, 0)
    out = OrientResult4()
    out.struct_size = C.sizeof(out)
    check(lib, lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), (C.c_double * 3)(*p), C.byref(opts), C.byref(out)))
    r = py_context.orient(xyz, p, hand=hand)
    assert 1 <= r.fit_tried <= 16 + 4 * 12 and out.fit_tried == r.fit_tried  # the 16, then 4 turned 12 ways
    assert bool(out.fits) == r.fits and out.fit_width == r.fit_width and out.demonstration == r.demonstration
    assert out.fit_shift == r.fit_shift and out.fit_yaw == r.fit_yaw
    assert r.fit_depth >= 0 and (r.fit_depth > 0 or not r.fits)  # a hand that fits has points over its palm
    np.testing.assert_allclose(r.pose[:3, 3], r.demonstrated_position + r.fit_shift * r.rotation[:, 1], atol=1e-9)
    np.testing.assert_array_equal(r.pose, np.array(out.pose[:]).reshape(4, 4))
    if r.fits:
        assert 0 < r.fit_width <= 0.15
    off = py_context.orient(xyz, p)
    assert off.fit_tried == 0 and not off.fits
    # An old result struct: everything up to demonstrated_position, nothing past it.
    buf = (C.c_uint8 * C.sizeof(OrientResult3))(*([0xAB] * C.sizeof(OrientResult3)))
    old = C.cast(buf, C.POINTER(OrientResult3)).contents
    old.struct_size = C.sizeof(OrientResult)
    check(lib, lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), (C.c_double * 3)(*p), C.byref(opts), buf))
    assert old.demonstration == r.demonstration and bytes(buf[C.sizeof(OrientResult):]) == b"\xab" * 24
    # A bad hand is refused, naming the field; a bad field in Python too.
    bad = OrientOptions3(C.sizeof(OrientOptions3), 0, None, None, 0, 0, 0.15, 0.07, 0.025, 0.06, 0.5, 65, 0)
    assert lib.grasp_orient(c_context[0], C.byref(c_frame(xyz)), (C.c_double * 3)(*p), C.byref(bad), C.byref(out)) != 0
    assert "candidates" in lib.grasp_error_message().decode()
    with pytest.raises(grasp.InvalidArgumentError, match="max_aperture"):
        py_context.orient(xyz, p, hand=grasp.HandFit(max_aperture=-1.0))
