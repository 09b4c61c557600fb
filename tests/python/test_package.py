"""The installed package: import, version, documentation."""

import os
import sys
from pathlib import Path

import pytest

import grasp

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(not os.environ.get("GRASP_EXPECT_INSTALLED"), reason="only when testing the installed package")
def test_package_is_the_installed_one_not_the_source_tree():
    here = Path(grasp.__file__).resolve()
    assert Path(sys.prefix).resolve() in here.parents, here
    assert (REPO / "python") not in here.parents


def test_version_and_public_names():
    assert grasp.__version__.count(".") == 2
    for name in grasp.__all__:
        assert hasattr(grasp, name), name


def test_orient_help_reads_like_documentation():
    doc = grasp.Context.orient.__doc__
    for words in ("grasp_point", "metres", "Returns", "Raises", "NoObjectError", "NotTrainedError",
                  "GIL", "tool z = approach direction"):
        assert words in doc, words


def test_every_public_class_and_function_has_a_docstring():
    import grasp.eval
    import grasp.plot
    for mod in (grasp, grasp.eval, grasp.plot, grasp.datasets, grasp.synthetic):
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if callable(obj):
                assert (obj.__doc__ or "").strip(), f"{mod.__name__}.{name}"


def test_options_take_keywords_and_reject_unknown_ones():
    o = grasp.TrainOptions(grid_size=30, svm=grasp.SvmOptions(select=False, params=grasp.SvmParams(degree=2)))
    assert o.grid_size == 30 and o.svm.select is False and o.svm.params.degree == 2
    o.svm.params.c = 5.0  # nested options are edited in place
    assert o.svm.params.c == 5.0
    assert "grid_size=30" in repr(o)
    with pytest.raises(TypeError, match="grid_sise"):
        grasp.TrainOptions(grid_sise=3)
    assert grasp.PreprocessOptions().iqr_step == 1.5  # the paper's
    assert grasp.RotationOptions().candidates == 6
    assert grasp.TrainOptions().grid_size == 50
    copy = o.copy()
    copy.grid_size = 7
    assert o.grid_size == 30


@pytest.mark.skipif(not os.environ.get("GRASP_EXPECT_INSTALLED"), reason="only when testing the installed package")
def test_installed_package_ships_its_drivers():
    shipped = Path(grasp.__file__).resolve().parent / "plugins"
    assert (shipped / "grasp_arm_dh.so").is_file() and (shipped / "grasp_camera_files.so").is_file()
    arm = grasp.Arm.open("arm_dh", {"preset": "wam7"})
    assert Path(arm.driver["path"]).resolve().parent == shipped
    assert arm.driver["name"] == "arm_dh"
