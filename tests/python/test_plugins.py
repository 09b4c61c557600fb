"""Driver plugins through the bindings: arm_dh kinematics, orient with an arm, camera_files."""

import os

import numpy as np
import pytest

import grasp
from pathlib import Path

from grasp.datasets import read_realsense_capture
from conftest import scene

# The deliberately broken test drivers (tests/plugins/broken), built beside the plugins.
BROKEN = os.environ.get("GRASP_TEST_BROKEN_DIR", "")


@pytest.fixture(scope="module")
def wam():
    return grasp.Arm.open("arm_dh", {"preset": "wam7"})


def test_fk_ik_round_trip(wam):
    assert wam.dof == 7 and isinstance(wam, grasp.ArmInterface)
    assert (wam.lower < wam.upper).all()
    q = 0.3 * (wam.lower + wam.upper) / 2 + np.array([0.2, 0.4, -0.1, 1.2, 0.3, -0.2, 0.1])
    pose = wam.fk(q)
    np.testing.assert_allclose(pose[:3, :3].T @ pose[:3, :3], np.eye(3), atol=1e-9)
    q2 = wam.ik(pose, seed=q)
    np.testing.assert_allclose(wam.fk(q2), pose, atol=1e-6)


def test_joint_names_are_the_drivers(wam):
    # The wam7 preset's names are barrett_model's; arm_urdf gives the URDF's.
    assert wam.joint_names[0] == "wam/base_yaw_joint" and len(wam.joint_names) == 7
    urdf = Path(__file__).resolve().parents[2] / "data" / "arms" / "urdf" / "panda.urdf"
    panda = grasp.Arm.open("arm_urdf", {"urdf": str(urdf)})
    assert panda.joint_names == ["panda_joint%d" % i for i in range(1, 8)]


def test_kinematics_errors(wam):
    far = np.eye(4)
    far[:3, 3] = [5.0, 0, 0]
    with pytest.raises(grasp.UnreachableError):
        wam.ik(far)
    with pytest.raises(grasp.InvalidArgumentError, match="7 joints"):
        wam.fk([0.0, 0.0])
    with pytest.raises(grasp.PluginError):
        grasp.Arm.open("no_such_driver_anywhere")
    with pytest.raises(grasp.GraspError):
        grasp.Arm.open("arm_dh", {"preset": "not-an-arm"})


def test_joints_and_teach_mode(wam):
    q = wam.read_joints()
    target = np.clip(q + 0.1, wam.lower, wam.upper)
    wam.move_to(target)
    np.testing.assert_allclose(wam.read_joints(), target)
    wam.teach(True)
    with pytest.raises(grasp.GraspError):
        wam.move_to(q)
    wam.teach(False)
    wam.move_to(q)


def test_orient_with_an_arm_gives_joints_reaching_the_pose(trained, wam):
    xyz, p = scene("box", theta=0.8)
    without = trained.orient(xyz, p)
    assert without.q is None and without.reachable is None
    r = trained.orient(xyz, p, arm=wam)
    np.testing.assert_array_equal(r.pose, without.pose)  # the arm changes nothing else
    assert r.reachable in (True, False)
    if r.reachable:
        assert r.q.shape == (7,)
        np.testing.assert_allclose(wam.fk(r.q), r.pose, atol=1e-6)
    with pytest.raises(grasp.InvalidArgumentError, match="ik_seed"):
        trained.orient(xyz, p, arm=wam, ik_seed=[0.0])


DATA = Path(__file__).resolve().parents[2] / "data"


def test_camera_files_replays_the_capture_read_by_the_helper():
    folder = DATA / "captures" / "realsense_tabletop" / "blue_mug"
    cam = grasp.Camera.open("camera_files", {"path": str(folder)})
    info = cam.info
    assert (info["width"], info["height"]) == (640, 480) and info["coords"] == grasp.Coords.SENSOR
    frame = cam.capture()
    ours, _ = read_realsense_capture(folder)
    assert frame.coords == grasp.Coords.SENSOR and frame.xyz.flags.writeable
    np.testing.assert_array_equal(np.isnan(frame.xyz), np.isnan(ours.xyz))
    np.testing.assert_allclose(frame.xyz, ours.xyz, atol=1e-5, equal_nan=True)
    np.testing.assert_array_equal(frame.rgb, ours.rgb)


def test_timing_table_has_an_ik_row_with_an_arm(trained, wam):
    import grasp.eval as ge
    t = ge.timing(trained, [scene("mug", theta=0.5)], repeat=2, arm=wam)
    assert not np.isnan(t.median_ms["IK"]) and "arm_dh" in t.to_markdown()


def test_cameras_and_arms_close_and_work_as_context_managers(tmp_path):
    with grasp.Camera.open("camera_sim", {"object": "mug"}) as cam:
        assert cam.capture().shape == (cam.info["height"], cam.info["width"])
    with pytest.raises(grasp.InvalidArgumentError, match="the camera is closed"):
        cam.capture()
    cam.close()  # a second close does nothing
    arm = grasp.Arm.open("arm_dh", {"preset": "wam7"})
    q = arm.read_joints()
    arm.close()
    arm.close()
    with pytest.raises(grasp.InvalidArgumentError, match="the arm is closed"):
        arm.fk(q)
    with grasp.Arm.open("arm_dh", {"preset": "ur5"}) as ur5:
        assert ur5.dof == 6
    with pytest.raises(grasp.InvalidArgumentError, match="the arm is closed"):
        ur5.read_joints()


@pytest.mark.skipif(not BROKEN, reason="GRASP_TEST_BROKEN_DIR (the build's broken test drivers) is not set")
def test_an_isolated_driver_that_crashes_raises_and_python_goes_on():
    good = grasp.Camera.open("camera_sim", {"object": "mug"}, isolated=True)
    assert good.info["isolated"] and good.info["driver_pid"] > 0
    reference = grasp.Camera.open("camera_sim", {"object": "mug"}).capture()
    np.testing.assert_array_equal(good.capture().xyz, reference.xyz)
    good.close()
    broken = grasp.Camera.open(BROKEN + "/broken_camera_crash.so", isolated=True)
    with pytest.raises(grasp.PluginError, match=r"killed by signal 11 \(SIGSEGV"):
        broken.capture()
    with pytest.raises(grasp.PluginError, match="the driver is gone"):
        broken.capture()
    hang = grasp.Arm.open(BROKEN + "/broken_arm_hang.so", isolated=True, call_timeout=0.2)
    with pytest.raises(grasp.PluginError, match="did not answer fk within 200 ms"):
        hang.fk([0.0, 0.0, 0.0])
    with pytest.raises(grasp.InvalidArgumentError, match="isolated drivers only"):
        grasp.Arm.open("arm_dh", {"preset": "wam7"}, call_timeout=1.0)
    assert grasp.Arm.open("arm_dh", {"preset": "wam7"}, isolated=True).driver["isolated"]
