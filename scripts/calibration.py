#!/usr/bin/python3
"""Calibration of the class probabilities (docs/ARCHITECTURE.md, "Class probabilities").

Trains on the simulator's paper-size training set of the built-in objects (seed 1), then
orients on views it has not seen: random placements (x, y, θ) of the six trained objects
(seed 2) and of the eight novel ones (seed 3), with the same camera and noise. Prints the
reliability table and the expected calibration error of the trained objects' predictions,
where the novel objects' probabilities land (the similar ones counted right when given their
similar class), and writes the reliability diagram to OUT.png.

Usage: PYTHONPATH=build/python calibration.py [TRIALS=30] [OUT=calibration]
"""
import sys

import numpy as np

import grasp
import grasp.eval as ev
import grasp.plot as gp
import grasp.sim as sim


def main():
    trials = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    out = sys.argv[2] if len(sys.argv) > 2 else "calibration"
    ds = grasp.Dataset()
    sim.generate_training_set(ds, seed=1)
    ctx = grasp.Context(seed=1)
    ctx.train(ds)
    trained = {o.name: o for o in sim.training_objects()}
    novel = {o.name: o for o in sim.novel_objects()}
    r = ev.placements(ctx, trained, trials=trials, seed=2, progress=False)
    p = [t["class_probability"] for t in r.trials]
    c = [t["correct"] for t in r.trials]
    cal = ev.calibration(p, c)
    print("## Trained objects, held-out placements\n")
    print(cal.to_markdown())
    n = ev.placements(ctx, novel, trials=trials, seed=3, progress=False,
                      expected={o.name: o.similar_to for o in novel.values()})
    print("## Novel objects\n")
    print("| object | similar to | predictions | mean probability | below 0.5 | right (similar class) |")
    print("|---|---|---|---|---|---|")
    for name, o in novel.items():
        rec = [t for t in n.trials if t["object"] == name]
        if not rec:
            continue
        pr = np.array([t["class_probability"] for t in rec])
        right = [t["correct"] for t in rec if t["correct"] is not None]
        print(f"| {name} | {o.similar_to or '— (completely novel)'} | {len(rec)} | {pr.mean():.2f} | "
              f"{np.mean(pr < 0.5):.0%} | {f'{np.mean(right):.0%}' if right else '–'} |")
    similar = [t for t in n.trials if t["correct"] is not None]
    if similar:
        cs = ev.calibration([t["class_probability"] for t in similar], [t["correct"] for t in similar])
        print(f"\nSimilar novel objects counted right when given their similar class: ECE {cs.ece:.3f} over "
              f"{cs.count} (accuracy {cs.accuracy:.1%}, mean probability {cs.mean_probability:.1%})")
    fig = gp.reliability(cal, label="trained, held-out placements")
    gp.save(fig, out + ".png")


if __name__ == "__main__":
    main()
