"""A small exact ray-caster for box-and-cylinder objects on a table, in numpy.

It renders organized xyz frames (base frame, z up, metres, NaN where a ray hits nothing) of a
scene with known geometry: a table top at z = 0 (|x − 0.6| < 0.5, |y| < 0.6) over a floor at
z = −0.75, one object standing on it, and a pinhole camera looking down at it from the robot's
head — the geometry of the C++ test fixture (tests/core/synthetic_scene.h). Use it to build
training sets and test scenes without the simulator; the library's own simulator (grasp.sim,
when built) adds meshes, stereo noise and a grasp check.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["Part", "SceneObject", "Camera", "Noise", "render", "side_grasp", "shapes",
           "novel_shapes", "SYMMETRY", "training_set", "grasp_point"]


@dataclass(frozen=True)
class Part:
    """A box (half extents) or a vertical cylinder (radius, radius, half height)."""
    cylinder: bool
    center: Tuple[float, float, float]
    half: Tuple[float, float, float]


@dataclass(frozen=True)
class SceneObject:
    """An object made of parts (object frame: z from the table) placed at (x, y, θ_z)."""
    parts: Tuple[Part, ...]
    x: float = 0.6
    y: float = 0.0
    theta: float = 0.0

    def placed(self, x: float = None, y: float = None, theta: float = None) -> "SceneObject":
        return replace(self, x=self.x if x is None else x, y=self.y if y is None else y,
                       theta=self.theta if theta is None else theta)

    @property
    def height(self) -> float:
        return max(p.center[2] + p.half[2] for p in self.parts)


@dataclass(frozen=True)
class Camera:
    """Pinhole camera (square pixels, principal point at the centre) looking at `target`."""
    width: int = 640
    height: int = 480
    focal: float = 560.0
    eye: Tuple[float, float, float] = (0.05, 0.0, 0.65)
    target: Tuple[float, float, float] = (0.6, 0.0, 0.05)

    def pose(self) -> np.ndarray:
        """Base-from-camera 4×4 (optical frame: x right, y down, z forward)."""
        eye, target = np.asarray(self.eye, float), np.asarray(self.target, float)
        z = target - eye
        z /= np.linalg.norm(z)
        x = np.cross(z, [0.0, 0.0, 1.0])
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        t = np.eye(4)
        t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, y, z, eye
        return t


@dataclass(frozen=True)
class Noise:
    """Gaussian range noise (metres along the ray) and a share of outliers thrown ±0.3 m."""
    sigma: float = 0.0
    outliers: float = 0.0
    seed: int = 7


def _hit_box(p: Part, o: np.ndarray, d: np.ndarray) -> np.ndarray:
    lo = np.asarray(p.center) - np.asarray(p.half)
    hi = np.asarray(p.center) + np.asarray(p.half)
    with np.errstate(divide="ignore", invalid="ignore"):
        ta = (lo - o) / d
        tb = (hi - o) / d
    t0 = np.minimum(ta, tb)
    t1 = np.maximum(ta, tb)
    parallel = np.abs(d) < 1e-12
    inside = (o >= lo) & (o <= hi)
    t0 = np.where(parallel, np.where(inside, -np.inf, np.inf), t0)
    t1 = np.where(parallel, np.where(inside, np.inf, -np.inf), t1)
    near, far = t0.max(axis=1), t1.min(axis=1)
    return np.where((near <= far) & (near > 0), near, np.inf)


def _hit_cylinder(p: Part, o: np.ndarray, d: np.ndarray) -> np.ndarray:
    r = p.half[0]
    zlo, zhi = p.center[2] - p.half[2], p.center[2] + p.half[2]
    ox, oy = o[:, 0] - p.center[0], o[:, 1] - p.center[1]
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = 2 * (ox * d[:, 0] + oy * d[:, 1])
    c = ox * ox + oy * oy - r * r
    disc = b * b - 4 * a * c
    best = np.full(len(o), np.inf)
    ok = (a > 1e-12) & (disc >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (-b - np.sqrt(np.where(ok, disc, 0))) / (2 * np.where(ok, a, 1))
    z = o[:, 2] + t * d[:, 2]
    side = ok & (t > 0) & (z >= zlo) & (z <= zhi)
    best = np.where(side, t, best)
    with np.errstate(divide="ignore", invalid="ignore"):
        tc = (zhi - o[:, 2]) / d[:, 2]
    x = ox + tc * d[:, 0]
    y = oy + tc * d[:, 1]
    cap = (np.abs(d[:, 2]) > 1e-12) & (tc > 0) & (x * x + y * y <= r * r)
    return np.where(cap, np.minimum(best, tc), best)


def render(obj: SceneObject, camera: Camera = Camera(), noise: Noise = Noise(),
           labels: bool = False):
    """Render the scene: float32 (H, W, 3) xyz in the base frame, NaN where nothing is hit.

    With ``labels=True`` also returns a uint8 (H, W) image: 0 nothing, 1 table or floor,
    2 the object.
    """
    pose = camera.pose()
    v, u = np.mgrid[0:camera.height, 0:camera.width]
    dc = np.stack([(u + 0.5 - camera.width / 2.0) / camera.focal,
                   (v + 0.5 - camera.height / 2.0) / camera.focal,
                   np.ones(u.shape)], axis=-1).reshape(-1, 3)
    d = dc @ pose[:3, :3].T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.broadcast_to(pose[:3, 3], d.shape)
    c, s = np.cos(obj.theta), np.sin(obj.theta)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    place = np.array([obj.x, obj.y, 0.0])
    oo = (o - place) @ rz          # rzᵀ (o − place), row-wise
    od = d @ rz
    # Only rays passing near the object's bounding sphere can hit it (a few % of the image).
    t_obj = np.full(len(d), np.inf)
    corners = np.array([np.asarray(p.center) + np.asarray(p.half) * np.array(sg)
                        for p in obj.parts for sg in ((1, 1, 1), (-1, -1, -1), (1, -1, 1), (-1, 1, -1))])
    centre = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
    radius = np.linalg.norm(corners - centre, axis=1).max() * 1.01 + 1e-6
    rel = centre - oo[0]
    along = od @ rel
    near = np.linalg.norm(rel) ** 2 - along ** 2 <= radius ** 2
    idx = np.nonzero(near)[0]
    if len(idx):
        so, sd = oo[idx], od[idx]
        ts = np.full(len(idx), np.inf)
        for p in obj.parts:
            ts = np.minimum(ts, _hit_cylinder(p, so, sd) if p.cylinder else _hit_box(p, so, sd))
        t_obj[idx] = ts
    t_bg = np.full(len(d), np.inf)
    down = d[:, 2] < 0
    with np.errstate(divide="ignore", invalid="ignore"):
        tt = -o[:, 2] / d[:, 2]
        tf = (-0.75 - o[:, 2]) / d[:, 2]
    q = o + tt[:, None] * d
    on_table = (np.abs(q[:, 0] - 0.6) < 0.5) & (np.abs(q[:, 1]) < 0.6)
    t_bg = np.where(down, np.where(on_table, tt, tf), t_bg)
    t = np.minimum(t_obj, t_bg)
    hit = np.isfinite(t)
    rng = np.random.default_rng(noise.seed)
    if noise.sigma > 0:
        t = t + noise.sigma * rng.standard_normal(len(t))
    if noise.outliers > 0:
        throw = rng.random(len(t)) < noise.outliers
        t = t + np.where(throw, (rng.random(len(t)) - 0.5) * 0.6, 0.0)
    xyz = (o + np.where(hit, t, np.nan)[:, None] * d).astype(np.float32)
    xyz = xyz.reshape(camera.height, camera.width, 3)
    if not labels:
        return xyz
    lab = np.where(~hit, 0, np.where(t_obj <= t_bg, 2, 1)).astype(np.uint8)
    return xyz, lab.reshape(camera.height, camera.width)


def side_grasp(obj: SceneObject, phi: float, h: float, radius: float) -> np.ndarray:
    """Tool pose (4×4) of a side grasp at world azimuth phi, height h, `radius` from the
    object's axis: tool z points horizontally into the object, y (closing) is horizontal."""
    radial = np.array([np.cos(phi), np.sin(phi), 0.0])
    z = -radial
    y = np.array([-np.sin(phi), np.cos(phi), 0.0])
    x = np.cross(y, z)
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2] = x, y, z
    t[:3, 3] = np.array([obj.x, obj.y, h]) + radius * radial
    return t


def _cyl(cx, cy, cz, r, hz):
    return Part(True, (cx, cy, cz), (r, r, hz))


def _box(cx, cy, cz, hx, hy, hz):
    return Part(False, (cx, cy, cz), (hx, hy, hz))


def shapes() -> Dict[str, SceneObject]:
    """Training objects: analogues of shapes with known symmetry (see SYMMETRY)."""
    return {
        "can": SceneObject((_cyl(0, 0, 0.07, 0.05, 0.07),)),
        "box": SceneObject((_box(0, 0, 0.05, 0.08, 0.03, 0.05),)),
        "mug": SceneObject((_cyl(0, 0, 0.05, 0.04, 0.05), _box(0.055, 0, 0.05, 0.015, 0.008, 0.03))),
        "ell": SceneObject((_box(0, 0, 0.04, 0.07, 0.02, 0.04), _box(0.05, 0.05, 0.04, 0.02, 0.04, 0.04))),
    }


def novel_shapes() -> Dict[str, SceneObject]:
    """Objects not in the training set, each named after the training class it resembles."""
    return {
        "tall can": SceneObject((_cyl(0, 0, 0.08, 0.045, 0.08),)),
        "flat box": SceneObject((_box(0, 0, 0.04, 0.09, 0.035, 0.04),)),
        "big mug": SceneObject((_cyl(0, 0, 0.055, 0.045, 0.055), _box(0.062, 0, 0.055, 0.017, 0.009, 0.03))),
    }


#: rotational symmetry order about the vertical of each built-in class: 1 asymmetric,
#: 2 partially symmetric (a half turn maps it onto itself), 0 symmetric (any rotation)
SYMMETRY = {"can": 0, "box": 2, "mug": 1, "ell": 1,
            "tall can": 0, "flat box": 2, "big mug": 1}


def grasp_point(xyz: np.ndarray, obj: SceneObject, label: Optional[np.ndarray] = None) -> np.ndarray:
    """A grasp point on the object's visible surface: the measured object point nearest
    half-way up its axis (needs the label image from ``render(..., labels=True)``, or picks the
    measured point nearest the axis point)."""
    target = np.array([obj.x, obj.y, obj.height * 0.5])
    pts = xyz.reshape(-1, 3).astype(float)
    ok = np.isfinite(pts).all(axis=1)
    if label is not None:
        ok &= label.reshape(-1) == 2
    cand = pts[ok]
    return cand[np.argmin(np.linalg.norm(cand - target, axis=1))]


def training_set(classes: Optional[Dict[str, SceneObject]] = None, views: int = 36,
                 demo_views: int = 12, camera: Camera = Camera(), noise: Noise = Noise(0.0015, 0.002),
                 progress: bool = False):
    """A paper-style training set: each class at `views` rotations (10° for 36), and side-grasp
    demonstrations (8 azimuths × 2 heights) at `demo_views` rotations (30° for 12)."""
    from ._grasp import Dataset
    if views % demo_views:
        raise ValueError("views must be a multiple of demo_views (each demonstrated view needs a view)")
    classes = shapes() if classes is None else classes
    ds = Dataset()
    items = [(n, s, i) for n, s in classes.items() for i in range(views)]
    if progress:
        from tqdm.auto import tqdm
        items = tqdm(items, desc="rendering views")
    for name, shape, i in items:
        theta = i * 2 * np.pi / views
        ds.add_view(name, theta, render(shape.placed(theta=theta), camera, replace(noise, seed=noise.seed + i + 1)))
    for name, shape in classes.items():
        for j in range(demo_views):
            theta = j * 2 * np.pi / demo_views
            o = shape.placed(theta=theta)
            poses = np.stack([side_grasp(o, theta + k * np.pi / 4, h, 0.04)
                              for k in range(8) for h in (0.03, 0.06)])
            ds.add_demonstrations(name, theta, poses)
    return ds
