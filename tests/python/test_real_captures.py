"""grasp.eval.real_captures on the repository's labelled RealSense captures (the CLI's
`grasp eval --captures` is compared with it in tests/tools/cli_test.sh)."""

import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import grasp
import grasp.eval as ev
import grasp.plot as gp

DATA = Path(__file__).resolve().parents[2] / "data"
CAPTURES = DATA / "captures" / "realsense_tabletop"


def test_the_shipped_captures_are_labelled():
    items = ev.labelled_captures(CAPTURES)
    assert [i["name"] for i in items] == sorted(p.name for p in CAPTURES.iterdir() if p.is_dir())
    assert {i["label"] for i in items} == {"025_mug", "003_cracker_box", "004_sugar_box", "006_mustard_bottle",
                                           "024_bowl", "cylinder", "pepper"}


def test_real_captures_counts_every_capture_once(trained):
    r = ev.real_captures(trained, CAPTURES)
    assert r.confusion.sum() == 10
    assert r.object_names[:len(r.class_names)] == r.class_names
    assert r.judged == 0 and np.isnan(r.accuracy)  # the synthetic classes are none of the labels
    for c in r.captures:
        assert "error" in c or (c["predicted"] in r.class_names and 0 < c["confidence"] <= 1)
    assert "| blue_mug | 025_mug (untrained) |" in r.to_markdown()
    fig = gp.confusion_matrix(r)
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()[-2:]] == ["unknown", "failed"]


def test_the_object_nearest_the_image_centre_is_judged(trained, tmp_path):
    # The same capture with its object named by a grasp point on it gives the same result.
    shutil.copytree(CAPTURES / "sugar", tmp_path / "sugar")
    (tmp_path / "sugar" / "label.json").write_text(json.dumps({"class": "x"}))
    default = ev.real_captures(trained, tmp_path).captures[0]
    ref = np.loadtxt(CAPTURES / "sugar" / "object_points.xyz")
    p = ref[np.argmin(np.linalg.norm(ref - ref.mean(axis=0), axis=1))]
    (tmp_path / "sugar" / "label.json").write_text(json.dumps({"class": "x", "grasp_point": p.tolist()}))
    pointed = ev.real_captures(trained, tmp_path).captures[0]
    assert default["predicted"] == pointed["predicted"]


@pytest.mark.parametrize("label, message", [
    ({"class": "mug", "colour": "red"}, 'unknown key "colour"'),
    ({"note": "no class"}, 'needs "class"'),
    ({"class": "mug", "grasp_point": [0, 1]}, '"grasp_point" must hold 3 finite numbers'),
])
def test_bad_label_files_are_refused_naming_the_file(tmp_path, label, message):
    (tmp_path / "cap").mkdir()
    (tmp_path / "cap" / "label.json").write_text(json.dumps(label))
    with pytest.raises(ValueError, match=message) as e:
        ev.labelled_captures(tmp_path)
    assert "label.json" in str(e.value)


def test_a_repeated_key_or_a_fifo_is_refused_not_read(tmp_path):
    (tmp_path / "cap").mkdir()
    (tmp_path / "cap" / "label.json").write_text('{"class": "mug", "class": "drill"}')
    with pytest.raises(ValueError, match="the key 'class' appears twice"):
        ev.labelled_captures(tmp_path)
    (tmp_path / "cap" / "label.json").unlink()
    os.mkfifo(tmp_path / "cap" / "label.json")  # would block an open() forever
    with pytest.raises(ValueError, match="not a regular file"):
        ev.labelled_captures(tmp_path)


def test_an_unreadable_capture_fails_alone(trained, tmp_path):
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "label.json").write_text(json.dumps({"class": "x"}))
    shutil.copytree(CAPTURES / "sugar", tmp_path / "sugar")
    r = ev.real_captures(trained, tmp_path)
    broken, sugar = r.captures
    assert "error" in broken and "predicted" in sugar and sugar["predicted"] is not None
    assert r.confusion[:, -1].sum() == 1


def test_a_folder_without_labels_is_refused(tmp_path):
    with pytest.raises(ValueError, match="holds no labelled capture"):
        ev.labelled_captures(tmp_path)


def test_class_probability_and_the_unknown_object_refusal(trained):
    import conftest
    xyz, p_g = conftest.scene("mug")
    assert trained.model_info().class_probabilities
    r = trained.orient(xyz, p_g)
    assert 0 < r.class_probability <= 1
    assert 0 <= r.most_probable_class < len(trained.class_names)
    with pytest.raises(grasp.UnknownObjectError, match=f'"{r.class_name}".*min_class_probability') as e:
        trained.orient(xyz, p_g, min_class_probability=r.class_probability + 0.5 * (1 - r.class_probability))
    assert e.value.status_name == "GRASP_E_UNKNOWN_OBJECT"
    assert trained.orient(xyz, p_g, min_class_probability=0.5 * r.class_probability).class_id == r.class_id
    with pytest.raises(grasp.InvalidArgumentError, match="min_class_probability"):
        trained.orient(xyz, p_g, min_class_probability=1.0)


def test_real_captures_counts_refusals_as_unknown(trained):
    r = ev.real_captures(trained, CAPTURES, min_class_probability=0.999)
    assert r.confusion[:, len(r.class_names)].sum() == sum("unknown" in c for c in r.captures)
    assert sum("unknown" in c for c in r.captures) >= 8  # nothing here is 99.9 % any synthetic shape


def test_calibration_table_and_ece():
    # Two bins: 0.25 predicted, right 1 of 4 (|0.25 − 0.25| = 0); 0.95 predicted, right 2 of 4.
    c = ev.calibration([0.25] * 4 + [0.95] * 4, [1, 0, 0, 0, 1, 1, 0, 0])
    assert [b["count"] for b in c.bins] == [4, 4]
    assert c.ece == pytest.approx(0.5 * 0 + 0.5 * abs(0.5 - 0.95))
    assert ev.calibration([1.0], [True]).bins[0]["hi"] == 1.0  # 1 falls in the last bin
    with pytest.raises(ValueError, match="retrain"):
        ev.calibration([-1.0], [True])
    fig = gp.reliability(c)
    assert "ECE 0.225" in fig.axes[0].get_legend().get_texts()[0].get_text()
