"""C++ failures arrive as grasp.GraspError subclasses carrying the C ABI status."""

import numpy as np
import pytest

import grasp
from conftest import scene

STATUSES = {
    -1: (grasp.InvalidArgumentError, ValueError), -2: (grasp.NotTrainedError, None),
    -3: (grasp.NoObjectError, None), -4: (grasp.UnreachableError, None),
    -5: (grasp.GraspIOError, OSError), -6: (grasp.CorruptFileError, None),
    -7: (grasp.VersionError, None), -8: (grasp.PluginError, None),
    -9: (grasp.CancelledError, None), -10: (grasp.OutOfMemoryError, MemoryError),
    -11: (grasp.InternalError, None),
}


@pytest.mark.parametrize("status", sorted(STATUSES))
def test_each_status_has_its_class(status):
    cls, builtin = STATUSES[status]
    with pytest.raises(cls) as e:
        grasp._grasp._raise_status(status, "the message")
    assert isinstance(e.value, grasp.GraspError)
    assert e.value.status == status and grasp.Status(status).value == status
    assert e.value.status_name == grasp.status_name(status)
    assert str(e.value) == "the message"
    if builtin:
        assert isinstance(e.value, builtin)


def test_real_failures_map_to_their_class(tmp_path):
    ctx = grasp.Context()
    with pytest.raises(grasp.NotTrainedError):
        ctx.orient(np.zeros((4, 4, 3), np.float32), [0, 0, 0])
    with pytest.raises(grasp.NotTrainedError):
        ctx.class_names
    with pytest.raises(grasp.GraspIOError, match="missing.model"):
        ctx.load(str(tmp_path / "missing.model"))
    (tmp_path / "junk.model").write_bytes(b"not a model at all" * 10)
    with pytest.raises(grasp.CorruptFileError):
        ctx.load(str(tmp_path / "junk.model"))
    with pytest.raises(grasp.NoObjectError):
        ctx.preprocess(np.full((20, 20, 3), np.nan, np.float32))
    with pytest.raises(grasp.InvalidArgumentError, match="grid_size"):
        grasp.TrainOptions(grid_size=1).validate()
    with pytest.raises(grasp.InvalidArgumentError):
        grasp.Dataset().add_view("", 0.0, np.zeros((4, 4, 3), np.float32))
    with pytest.raises(grasp.InvalidArgumentError, match="no views"):
        ctx.train(grasp.Dataset())
    assert not ctx.trained


def test_orient_far_from_every_object_is_no_object(trained):
    xyz, _ = scene()
    with pytest.raises(grasp.NoObjectError):
        trained.orient(xyz, [0.2, 0.5, 0.3])
    with pytest.raises(grasp.InvalidArgumentError, match="non-finite"):
        trained.orient(xyz, [np.nan, 0, 0])
