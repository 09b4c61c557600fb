"""Dataset helpers: find the real data, read real captures, summarise datasets.

Real captures (the ``data/`` folder of a clone of the project, or ``$GRASP_DATA_DIR``) are
read in their sensor frame (``Coords.SENSOR``): no camera-to-table transform is known, and the
library estimates "up" from the dominant plane.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Dict, Optional, Tuple

import numpy as np

from . import _grasp

__all__ = ["data_dir", "shared_data_dir", "depth_to_xyz", "read_realsense_capture", "summary"]


def data_dir() -> Optional[Path]:
    """The real-data folder (YCB meshes, PCL clouds, RealSense captures, arm tables; see its
    README.md), or None when absent: $GRASP_DATA_DIR, else the ``data/`` folder of the project
    clone holding the current folder (or the package)."""
    env = os.environ.get("GRASP_DATA_DIR")
    if env:
        return Path(env) if Path(env).is_dir() else None
    for start in (Path.cwd().resolve(), Path(__file__).resolve().parent):
        for folder in (start, *start.parents):
            candidate = folder / "data"
            if (candidate / "README.md").is_file() and (candidate / "captures" / "realsense_tabletop").is_dir():
                return candidate
    return None


# The earlier name of data_dir (the data lived in ../shared/data then).
shared_data_dir = data_dir


def depth_to_xyz(depth_m: np.ndarray, fx: float, fy: float, cx: float, cy: float) -> np.ndarray:
    """Organized float32 (H, W, 3) points in the camera optical frame (x right, y down, z
    forward) from a depth image in metres (0 or NaN: no measurement → NaN)."""
    depth = np.asarray(depth_m, np.float64)
    h, w = depth.shape
    v, u = np.mgrid[0:h, 0:w]
    z = np.where(depth > 0, depth, np.nan)
    xyz = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], axis=-1)
    return np.ascontiguousarray(xyz, dtype=np.float32)


def read_realsense_capture(folder) -> Tuple[_grasp.Frame, dict]:
    """Read a ``captures/realsense_tabletop/<name>`` folder (color.png, depth.png in mm,
    intrinsics.json): a sensor-frame Frame with colour, and the intrinsics (plus
    ``object_points``, the authors' segmentation, when present)."""
    from PIL import Image
    folder = Path(folder)
    intr = json.loads((folder / "intrinsics.json").read_text())
    depth = np.asarray(Image.open(folder / "depth.png"), np.float64) * float(intr.get("depth_unit_m", 0.001))
    rgb = np.ascontiguousarray(np.asarray(Image.open(folder / "color.png").convert("RGB"), np.uint8))
    xyz = depth_to_xyz(depth, intr["fx"], intr["fy"], intr["cx"], intr["cy"])
    obj = folder / "object_points.xyz"
    if obj.is_file():
        intr["object_points"] = np.loadtxt(obj, dtype=np.float64).reshape(-1, 3)
    return _grasp.Frame(xyz, rgb, _grasp.Coords.SENSOR), intr


def summary(dataset: _grasp.Dataset) -> Dict[str, Dict[str, int]]:
    """Views and demonstrations per class."""
    ids, _ = dataset.view_labels()
    demo_classes = [dataset.demonstration(i).class_id for i in range(dataset.demonstration_count)]
    out = {}
    for cid, name in enumerate(dataset.class_names):
        out[name] = {"views": int(np.sum(ids == cid)), "demonstrations": int(demo_classes.count(cid))}
    return out
