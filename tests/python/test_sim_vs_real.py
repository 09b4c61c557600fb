"""The active-stereo noise preset against the real RealSense captures it was not fitted on
(scripts/sim_vs_real.py; docs/SIMULATOR.md, "Simulated vs real"): the held-out five agree
within the tolerances the documentation states, and better than the passive model does."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

sim = pytest.importorskip("grasp.sim")

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("sim_vs_real", ROOT / "scripts" / "sim_vs_real.py")
svr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(svr)
DATA = str(ROOT / "data")

# Mean |sim − real| over the held-out captures: K and object pixels relative, the rest in
# percentage points. The documented tolerances.
TOLERANCE = {"K": 0.10, "pixels": 0.25, "object_holes": 3.0, "band_right": 12.0, "band_below": 12.0,
             "band_left": 12.0}


@pytest.fixture(scope="module")
def held_out():
    out = {}
    for name in svr.REALSENSE_CHECK:
        cap = str(Path(DATA) / "captures" / "realsense_tabletop" / name)
        real = svr.realsense_real(cap)
        mesh = svr.realsense_mesh(DATA, name)
        out[name] = (real, {p: svr.realsense_sim(cap, mesh, sim.noise_preset(p)) for p in ("active_stereo", "passive_stereo")})
    return out


def mean_error(held_out, preset, key):
    return np.mean([svr.realsense_error(real, sims[preset], key) for real, sims in held_out.values()])


@pytest.mark.parametrize("key", sorted(TOLERANCE))
def test_active_preset_agrees_with_held_out_captures(held_out, key):
    assert mean_error(held_out, "active_stereo", key) <= TOLERANCE[key]


def test_active_preset_is_closer_than_passive_where_the_sensors_differ(held_out):
    # The passive model's matcher band and mixed (not dropped) edge pixels leave the table
    # noise and the band right of objects unlike a RealSense's.
    for key in ("K", "band_right", "object_holes"):
        assert mean_error(held_out, "active_stereo", key) < mean_error(held_out, "passive_stereo", key), key


def test_simulated_depth_is_in_whole_millimetres_like_the_captures(held_out):
    cap = str(Path(DATA) / "captures" / "realsense_tabletop" / "sugar")
    import grasp
    with grasp.Camera.open("camera_files", {"path": cap}) as c:
        frame = c.capture()
    scene = sim.Scene()
    scene.camera = sim.camera_like(frame, base=sim.camera_preset("realsense_d435"))
    depth = sim.render(scene, sim.noise_preset("active_stereo"), 3).depth
    z = depth[np.isfinite(depth)] * 1000
    assert z.size > 50000
    assert np.max(np.abs(z - np.round(z))) < 1e-3
