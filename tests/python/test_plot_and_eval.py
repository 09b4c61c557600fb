"""grasp.eval on a small synthetic set, and every plot function without a display."""

import json

import numpy as np
import pytest
from matplotlib.figure import Figure

import grasp
import grasp.eval as ge
import grasp.plot as gp
import grasp.synthetic as gs
from conftest import CAMERA, scene, train_options


@pytest.fixture(scope="module")
def cv(dataset):
    return ge.cross_validation(dataset, train_options(), progress=False)


def test_confusion_matrix_counts():
    m = ge.confusion_matrix([0, 0, 1, 2, 2], [0, 1, 1, 2, 0], 3)
    assert m.tolist() == [[1, 1, 0], [0, 1, 0], [1, 0, 1]]


def test_rotation_error_respects_symmetry():
    assert ge.rotation_error(0.1, 2 * np.pi - 0.1) == pytest.approx(0.2)
    assert ge.rotation_error(np.pi + 0.05, 0.0, symmetry=2) == pytest.approx(0.05)
    assert ge.rotation_error(np.pi, 0.0, symmetry=1) == pytest.approx(np.pi)


def test_classification_and_rotation_results(cv, tmp_path):
    c = ge.classification(cv)
    assert c.confusion.sum() == len(cv.true_class)
    assert c.accuracy == pytest.approx(np.trace(c.confusion) / c.confusion.sum())
    assert c.accuracy == pytest.approx(cv.accuracy)
    r = ge.rotation_errors(cv, gs.SYMMETRY)
    assert set(r.errors) == {"symmetric", "partially symmetric", "asymmetric"}
    assert r.step == pytest.approx(np.pi / 6)
    assert sum(len(e) for e in r.errors.values()) == len(cv.true_class)
    assert all(0 <= v <= 1 for v in r.within_one_step.values())
    with pytest.raises(KeyError):
        ge.rotation_errors(cv, {"mug": 1})
    c.save(tmp_path)
    data = json.loads((tmp_path / "classification.json").read_text())
    assert data["accuracy"] == c.accuracy and data["paper_accuracy"] == 0.9769
    assert "97.69%" in (tmp_path / "classification.md").read_text()


def test_placements_and_timing(trained):
    res = ge.placements(trained, {"mug": gs.shapes()["mug"], "box": gs.shapes()["box"]}, trials=3,
                        camera=CAMERA, progress=False)
    assert res.table.sum() + res.failures == 6 and res.table.shape == (2, 4)
    assert len(res.trials) == res.table.sum()
    novel = ge.placements(trained, {"big mug": gs.novel_shapes()["big mug"]}, trials=2, camera=CAMERA,
                          expected={"big mug": "mug"}, name="novel_objects", progress=False)
    assert novel.paper_accuracy == ge.PAPER["novel_objects_accuracy"]
    t = ge.timing(trained, [scene()], repeat=2)
    assert t.calls == 2 and t.stages[-1] == "total" and np.isnan(t.median_ms["IK"])
    assert t.median_ms["total"] >= t.median_ms["outlier removal"]
    assert t.paper_ms["total"] == 495.3


def test_every_plot_function_draws_without_a_display(cv, trained):
    xyz, p = scene()
    figures = [
        gp.confusion_matrix(ge.classification(cv)),
        gp.confusion_matrix(ge.placements(trained, {"mug": gs.shapes()["mug"]}, trials=2, camera=CAMERA,
                                          progress=False), normalize=False),
        gp.rotation_error_histogram(ge.rotation_errors(cv, gs.SYMMETRY)),
        gp.timing_bars(ge.timing(trained, [(xyz, p)], repeat=1)),
        gp.approach(grasp.Frame(xyz), trained.orient(xyz, p), trained.preprocess(xyz, p)),
        gp.approach(xyz, trained.orient(xyz, p).pose),
    ]
    for fig in figures:
        assert isinstance(fig, Figure)
        png = gp.to_png(fig, dpi=40)
        assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_gripper_lines_follow_the_tool_axes():
    pose = np.eye(4)
    pose[:3, 3] = [1, 2, 3]
    lines = gp.gripper_lines(pose, width=0.1, depth=0.05)
    np.testing.assert_allclose(lines[0, 0], [1, 2.05, 3])     # a fingertip, +y/2
    np.testing.assert_allclose(lines[3, 0], [1, 2, 2.95])     # the palm, behind along −z
