"""grasp demo and grasp.eval run one protocol: the experiments of `grasp demo --quick --seed S`
written by hand in Python over the demo's own model — the library's trial runner with the same
seed, arm and judge, random placements and novel objects first, then grasp.eval.grasp_success
on that runner; and grasp.eval.placements with the seed — give the numbers in the demo's
results.json, exactly.

Usage: demo_vs_python_test.py GRASP_TOOL PYTHON_PACKAGE_DIR SCRATCH"""
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

tool, package, scratch = sys.argv[1], sys.argv[2], Path(sys.argv[3])
sys.path.insert(0, package)
import grasp  # noqa: E402
import grasp.eval as ev  # noqa: E402
import grasp.sim as sim  # noqa: E402

SEED = 3
shutil.rmtree(scratch, ignore_errors=True)
scratch.mkdir(parents=True)
judge = "physics" if sim.HAVE_PHYSICS else "geometric"
subprocess.run([tool, "demo", "--quick", "--seed", str(SEED), "--judge", judge, "--out", str(scratch / "demo")],
               check=True, stdout=subprocess.DEVNULL)
demo = json.loads((scratch / "demo" / "results.json").read_text())

context = grasp.Context(seed=SEED)
context.load(str(scratch / "demo" / "model.grasp"))
train = [sim.builtin(n) for n in demo["training_set"]["objects"]]
novel = [sim.builtin(n) for n in sim.builtin_names() if sim.builtin(n).set == sim.ObjectSet.NOVEL]
scene = sim.Scene()
arm = grasp.Arm.open("arm_dh", {"preset": demo["arm"], "base": [float(v) for v in scene.arm.base_pose.reshape(-1)]})
runner = sim.TrialRunner(context, scene=scene, seed=SEED, arm=arm, fit_check=demo["fit_check"],
                         physics=sim.PhysicsJudge() if judge == "physics" else None)
failures = []


def same(what, mine, theirs):
    if mine != theirs:
        failures.append(f"{what}: python {mine!r}, demo {theirs!r}")


views_per_object = demo["training_set"]["views"] // len(train)
# Experiments 1 and 4: the demo's quick training set simulated again from the seed, and
# grasp.eval.leave_one_out on it (the library's experiment) gives the demo's documents.
dataset = grasp.Dataset()
sim.generate_training_set(dataset, objects=train, views=views_per_object, demo_stride=1, demo_scale=0.25, seed=SEED)
loo = ev.leave_one_out(dataset, seed=SEED, view_step_deg=360.0 / views_per_object)
same("leave-one-out", loo["leave_one_out"], demo["leave_one_out"])
same("rotation", loo["rotation"], demo["rotation"])
placements = runner.random_placements(train, placements=5, view_step_deg=360.0 / views_per_object)
same("random placements", placements, demo["random_placements"])
same("novel objects", runner.novel_objects(novel, trials=3), demo["novel_objects"])
# grasp.eval.placements draws the demo's placements too (a runner of its own from the seed).
table = ev.placements(context, {o.name: o for o in train}, trials=5, seed=SEED, progress=False)
same("grasp.eval.placements", [list(map(int, row)) for row in table.table],
     [row[:-1] for row in demo["random_placements"]["confusion"]])
g = ev.grasp_success(context, train + novel, rotations=3, runner=runner, progress=False)
for group, key in (("trained", "trained"), ("similar novel", "similar_novel"), ("completely novel", "completely_novel")):
    theirs = demo["grasp_success"][key]
    if theirs["trials"] == 0:
        same(f"{group}: no trials", group in g.rates, False)
        continue
    same(f"{group} success", g.rates[group], theirs["success"])
    mine = [t for t in g.trials if t["group"] == group]
    same(f"{group} trials", len(mine), theirs["trials"])
    same(f"{group} failures", sum(not t["ok"] for t in mine), theirs["trials"] - theirs["successes"])
    if judge == "physics":
        same(f"{group} held", g.physics_rates[group], theirs["physics"]["success"])
        same(f"{group} closed", g.physics_closed_rates[group], theirs["physics"]["closed"]["success"])
        same(f"{group} agreement", g.agreement[group], theirs["physics"]["agreement"])
# The trials' own records agree with the demo's list of failed trials.
failed = [(t["object"], round(math.degrees(t["theta"]), 6)) for t in g.trials if not t["ok"]]
listed = [(t["object"], round(t["theta_deg"], 6)) for key in ("trained", "similar_novel", "completely_novel")
          for t in demo["grasp_success"][key]["failed_trials"]]
same("failed trials", sorted(failed), sorted(listed))
same("orients", runner.timing()["orients"], demo["timing_ms"]["orients"])

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print(f"grasp demo --quick --seed {SEED} ({judge}) and grasp.eval agree: {len(g.trials)} grasps, "
      f"{placements['trials']} placements")
