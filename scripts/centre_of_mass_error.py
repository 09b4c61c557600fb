#!/usr/bin/python3
"""How far the run-time estimate of an object's centre of mass (src/core/centre_of_mass.h,
grasp.estimate_centre_of_mass) is from the true one, on the simulator's views.

Each training object (the built-ins, and the YCB scans of data/meshes/ycb that `grasp demo
--mesh-dir` trains on) stands at VIEWS random placements per seed — the protocol's region
(grasp.sim.PLACEMENT_X, PLACEMENT_Y), any heading — rendered by the default stereo camera
with its noise; layer 1 (Context.preprocess at the protocol's grasp point) isolates the object,
and its points and the camera centre give the estimate. The truth is the centre of mass of the
mesh's solid (grasp.sim.Scene.centre_of_mass, the physics judge's). The error that matters
for a grip is horizontal (gravity's torque about a horizontal closing axis), so both the
horizontal and the 3-D distance are reported: median and 90th percentile, per object set.

    centre_of_mass_error.py tune    seed 1: the depth_share sweep the default was chosen on
    centre_of_mass_error.py check   seeds 2-6 (held out): the default's error, and the mean's
    centre_of_mass_error.py all     both

Needs the built Python module (PYTHONPATH=build/python). Prints Markdown tables."""
import os
import sys

import numpy as np

import grasp
import grasp.sim as sim

VIEWS = 24
HERE = os.path.dirname(os.path.abspath(__file__))
YCB = os.path.join(HERE, "..", "data", "meshes", "ycb")
YCB_TRAIN = ["002_master_chef_can", "035_power_drill", "006_mustard_bottle", "025_mug", "021_bleach_cleanser",
             "022_windex_bottle"]


def object_sets():
    builtin = [sim.builtin(n) for n in sim.builtin_names() if sim.builtin(n).set == sim.ObjectSet.TRAINING]
    return {"built-in": builtin, "YCB scans": sim.mesh_folder(YCB, YCB_TRAIN)}


def views(objects, seed):
    """(points, viewpoint, truth) of each object at VIEWS placements drawn from `seed`."""
    rng = np.random.default_rng(seed)
    context = grasp.Context(seed=seed)
    scene = sim.Scene()
    camera = scene.camera.pose[:3, 3]
    out = []
    for obj in objects:
        got = 0
        while got < VIEWS:
            x = rng.uniform(*sim.PLACEMENT_X)
            y = rng.uniform(*sim.PLACEMENT_Y)
            theta = rng.uniform(0, 2 * np.pi)
            scene.set_object(obj, x=x, y=y, theta=theta)
            frame = sim.render(scene, seed=int(rng.integers(1 << 31)))
            clicked = sim.grasp_point(frame.xyz, frame.label)
            if clicked is None:
                continue
            try:
                r = context.preprocess(frame.frame, grasp_point=clicked[0])
            except grasp.GraspError:
                continue
            out.append((obj.name, np.asarray(r.points), camera, scene.centre_of_mass))
            got += 1
    return out


def errors(samples, depth_share):
    horizontal, full = [], []
    for _, points, camera, truth in samples:
        e = grasp.estimate_centre_of_mass(points, camera, depth_share) - truth
        horizontal.append(np.hypot(e[0], e[1]))
        full.append(np.linalg.norm(e))
    return np.array(horizontal), np.array(full)


def row(name, samples, depth_share, label):
    h, f = errors(samples, depth_share)
    return (f"| {name} | {label} | {len(h)} | {100 * np.median(h):.1f} | {100 * np.percentile(h, 90):.1f} | "
            f"{100 * np.median(f):.1f} | {100 * np.percentile(f, 90):.1f} |")


def header(title):
    print(f"\n{title}\n\n| objects | estimate | views | horizontal median (cm) | horizontal p90 (cm) | "
          "3-D median (cm) | 3-D p90 (cm) |\n|---|---|---|---|---|---|---|")


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else "all"
    if mode not in ("tune", "check", "all"):
        sys.exit(__doc__)
    sets = object_sets()
    if mode in ("tune", "all"):
        header("Seed 1 (tuning): depth_share swept")
        for name, objects in sets.items():
            samples = views(objects, 1)
            print(f"| {name} | points' mean | {len(samples)} | " + " | ".join(
                f"{100 * v:.1f}" for v in mean_errors(samples)) + " |")
            for share in (0.0, 0.5, 0.8, 1.0, 1.2, 1.5):
                print(row(name, samples, share, f"depth_share {share}"))
    if mode in ("check", "all"):
        header(f"Seeds 2-6 (held out): the default depth_share {grasp.CENTRE_DEPTH_SHARE}")
        for name, objects in sets.items():
            samples = [s for seed in range(2, 7) for s in views(objects, seed)]
            print(f"| {name} | points' mean | {len(samples)} | " + " | ".join(
                f"{100 * v:.1f}" for v in mean_errors(samples)) + " |")
            print(row(name, samples, grasp.CENTRE_DEPTH_SHARE, "default"))


def mean_errors(samples):
    """The points' mean as the estimate (no viewpoint): horizontal median, p90, 3-D median, p90."""
    h, f = [], []
    for _, points, _, truth in samples:
        e = points.mean(axis=0) - truth
        h.append(np.hypot(e[0], e[1]))
        f.append(np.linalg.norm(e))
    return np.median(h), np.percentile(h, 90), np.median(f), np.percentile(f, 90)


if __name__ == "__main__":
    main()
