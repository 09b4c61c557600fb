#!/usr/bin/python3
"""Record planned grasps for the physics judge's time-step test (tests/physics).

Trains on the built-in training objects (12 views, a quarter of the demonstrations, seed 9,
as `grasp demo --quick` does at its own seed), then orients every built-in object at
ROTATIONS rotations at (0.6, 0) m with layer 3's fit check, and writes each oriented pose as
one trial: the object's name, its rotation and the planned tool pose. The physics tests judge
these trials at two time steps; nothing in them depends on how the judge judged them here.

    PYTHONPATH=build/python scripts/record_physics_trials.py tests/physics/data/planned_trials.json
"""
import json
import sys

import numpy as np

import grasp
from grasp import eval as geval
from grasp import sim

ROTATIONS = 5


def main(out_path: str) -> None:
    names = sim.builtin_names()
    dataset = grasp.Dataset()
    sim.generate_training_set(dataset, sim.training_objects(), views=12, demo_stride=1, demo_scale=0.25, seed=9,
                              progress=None)
    context = grasp.Context(seed=9)
    context.train(dataset)
    hand = sim.Hand()
    fit = grasp.HandFit()
    for k in ("max_aperture", "finger_length", "finger_width", "palm_width", "friction"):
        setattr(fit, k, getattr(hand, k))
    trials = []
    for name in names:
        obj = sim.builtin(name)
        for k in range(ROTATIONS):
            theta = 2 * np.pi * (k + 0.5) / ROTATIONS
            xyz, _, p_g, _ = geval.render_placement(obj, 0.6, 0.0, theta, None, None, 9 * 7919 + k)
            if p_g is None:
                continue
            try:
                r = context.orient(grasp.Frame(xyz), p_g, hand=fit)
            except grasp.GraspError:
                continue
            trials.append({"object": name, "theta": theta, "tool_pose": np.asarray(r.pose).reshape(-1).tolist()})
    doc = {"format": "grasp planned physics trials 1",
           "made_by": "scripts/record_physics_trials.py",
           "placement": "built-in object at x 0.6 m, y 0, turned by theta (rad) about z; default scene",
           "trials": trials}
    with open(out_path, "w") as f:  # a trial a line
        head = json.dumps({k: v for k, v in doc.items() if k != "trials"}, indent=1)[:-2]
        f.write(head + ',\n "trials": [\n' + ",\n".join("  " + json.dumps(t) for t in trials) + "\n ]\n}\n")
    print(f"{len(trials)} trials written to {out_path}")


if __name__ == "__main__":
    main(sys.argv[1])
