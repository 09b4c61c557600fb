"""grasp — how should a robot hand approach an unknown object to grasp it?

Python bindings of the grasp library (Balaguer & Carpin's three-layer learner): from one
organized point cloud of an object on a table and a grasp point p_g, remove the table and
outliers, classify the object, estimate its rotation about the vertical, and return the hand
orientation of the nearest human-demonstrated grasp.

Units are metres and radians; the base frame has z up, x forward, y left; poses are 4×4 numpy
arrays; the tool frame's z is the approach direction and y the closing direction.

Main objects::

    ds = grasp.Dataset()                      # views + demonstrations
    ds.add_view("mug", alpha, grasp.Frame(xyz, rgb))
    ds.add_demonstration("mug", alpha, pose_4x4)
    ctx = grasp.Context(seed=1)
    ctx.train(ds, grasp.TrainOptions())
    r = ctx.orient(grasp.Frame(xyz), p_g)     # r.class_name, r.alpha_g, r.rotation, r.pose

Frames are numpy arrays used in place (float32 (H, W, 3) xyz, uint8 (H, W, 3) rgb); a wrong
dtype or layout raises TypeError instead of copying. Errors are :class:`GraspError`
subclasses carrying the C ABI status. Long calls release the GIL.

Submodules: :mod:`grasp.eval` (the paper's experiments), :mod:`grasp.plot` (figures),
:mod:`grasp.datasets` (building, loading and locating data), :mod:`grasp.synthetic` (a small
numpy ray-caster of box-and-cylinder objects on a table).
"""

import os as _os

# Driver plugins shipped inside the package (an installed wheel): searched after the user's own
# GRASP_PLUGIN_PATH folders. The plugin host reads the variable at each open.
_PLUGINS = _os.path.join(_os.path.dirname(__file__), "plugins")
if _os.path.isdir(_PLUGINS):
    _os.environ["GRASP_PLUGIN_PATH"] = _os.pathsep.join(
        p for p in (_os.environ.get("GRASP_PLUGIN_PATH", ""), _PLUGINS) if p)

from . import errors
from .errors import (CancelledError, CorruptFileError, GraspError, GraspIOError, InternalError,
                     InvalidArgumentError, NoObjectError, NotTrainedError, OutOfMemoryError,
                     PluginError, UnknownObjectError, UnreachableError, VersionError)
from ._grasp import (Arm, ArmInterface, Camera, CameraGeometry, CameraSource, Context, Coords, CrossValidation, Dataset, Demonstration, DemoReference,
                     Frame, HandFit, LogLevel, ModelInfo, OrientResult, PreprocessOptions,
                     PreprocessResult, RotationOptions, Status, SvmOptions, SvmParams, SvmReport,
                     TeachSession, TrainOptions, TrainReport, TrainStage, View, measure_camera, read_pcd, status_name,
                     write_pcd, estimate_centre_of_mass, CENTRE_DEPTH_SHARE, CLUTTER_CONCAVITY_ANGLE)
from ._grasp import __version__
from . import _grasp as _module

#: whether the library was built with the simulator (grasp.sim)
HAVE_SIM = hasattr(_module, "sim")
from . import datasets, synthetic  # noqa: E402  (eval and plot import matplotlib/tqdm lazily: import them explicitly)

__all__ = [
    "Arm", "ArmInterface", "Camera", "CameraGeometry", "CameraSource", "Context", "Coords", "CrossValidation", "Dataset", "Demonstration", "DemoReference", "Frame",
    "HandFit", "LogLevel", "ModelInfo", "OrientResult", "PreprocessOptions", "PreprocessResult",
    "RotationOptions", "Status", "SvmOptions", "SvmParams", "SvmReport", "TeachSession", "TrainOptions",
    "TrainReport", "TrainStage", "View", "measure_camera", "read_pcd", "status_name", "write_pcd",
    "estimate_centre_of_mass", "CENTRE_DEPTH_SHARE", "CLUTTER_CONCAVITY_ANGLE",
    "GraspError", "InvalidArgumentError", "NotTrainedError", "NoObjectError", "UnreachableError",
    "GraspIOError", "CorruptFileError", "VersionError", "PluginError", "CancelledError",
    "OutOfMemoryError", "InternalError", "UnknownObjectError", "errors", "__version__", "HAVE_SIM", "datasets", "synthetic",
]
