"""The paper's experiments (ARCHITECTURE §7), each a function returning a result object.

Every result carries the paper's figure beside its own (``paper``), and can be written as JSON
and Markdown (``save(folder)``); :mod:`grasp.plot` draws them.

1. :func:`classification` — leave-one-out classification, confusion matrix and accuracy
   (paper Table 2: 97.69 %), from :func:`cross_validation`.
2. :func:`placements` — random placements of trained objects: position, rotation, distance
   (paper Table 3: 90.00 %).
3. :func:`placements` on novel objects with ``expected`` — the association table
   (paper Table 4: 84.17 %).
4. :func:`rotation_errors` — layer 2 leave-one-out, errors split by symmetry (paper Fig. 9:
   87.5 % of asymmetric and 75 % of partially symmetric views within one step).
5. :func:`grasp_success` — end-to-end grasping with the simulator's grasp check (paper:
   81.66 % trained, 76.66 % similar novel, 83.33 % completely novel objects).
6. :func:`timing` — per-stage times against the paper's Table 5 (Matlab).
7. :func:`real_captures` — a model judged on labelled real captures (``grasp eval
   --captures``; the folder layout in docs/captures-format.md).

Scenes for 2, 3 and 6 are rendered by the simulator (grasp.sim objects) or by
:func:`grasp.synthetic.render` (exact ray casting of box-and-cylinder objects).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence

import numpy as np

from . import _grasp
from . import errors, synthetic

__all__ = ["PAPER", "cross_validation", "confusion_matrix", "ClassificationResult",
           "classification", "RotationResult", "rotation_errors", "rotation_error",
           "PlacementResult", "placements", "GraspSuccessResult", "grasp_success", "TimingResult",
           "timing", "PAPER_TIMING_MS", "render_placement", "RealCapturesResult", "real_captures",
           "labelled_captures", "CalibrationResult", "calibration", "leave_one_out"]

#: the paper's figures (Balaguer & Carpin), for comparison: Tables 2 (leave-one-out), 3 (random
#: placements), 4 (novel objects), Fig. 9 (rotation) and §IV (grasp success); one table for the
#: library, the CLI and this package (src/core/paper.h)
PAPER = _grasp.PAPER

#: paper Table 5, milliseconds per stage (Matlab implementation)
PAPER_TIMING_MS = _grasp.PAPER_TIMING_MS

# Our stages (OrientResult.timings keys) for each row of Table 5.
_STAGE_OF_ROW = {"outlier removal": "preprocess", "classification": "classify",
                 "nearest neighbour": "approach", "wrist": "rotation", "IK": "ik", "total": "total"}


class _Result:
    """JSON and Markdown output shared by the result classes."""

    name = "result"

    def to_dict(self) -> dict:
        def conv(v):
            if isinstance(v, np.ndarray):
                return v.tolist()
            if isinstance(v, (np.floating, np.integer)):
                return v.item()
            if isinstance(v, dict):
                return {str(k): conv(x) for k, x in v.items()}
            if isinstance(v, (list, tuple)):
                return [conv(x) for x in v]
            return v
        return {k: conv(v) for k, v in asdict(self).items()}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1, allow_nan=True)

    def to_markdown(self) -> str:  # overridden
        return f"# {self.name}\n"

    def save(self, folder) -> Path:
        """Write <name>.json and <name>.md into folder (created); returns the folder."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{self.name}.json").write_text(self.to_json())
        (folder / f"{self.name}.md").write_text(self.to_markdown())
        return folder

    def __str__(self) -> str:
        return self.to_markdown()


def _progress_bar(enabled: bool, desc: str):
    """A (callback, close) pair driving a tqdm bar from fraction-of-work callbacks."""
    if not enabled:
        return None, lambda: None
    from tqdm.auto import tqdm
    bar = tqdm(total=1000, desc=desc, unit="‰", leave=False)

    def callback(stage, fraction):
        bar.update(max(0, int(fraction * 1000) - bar.n))

    return callback, bar.close


def cross_validation(dataset: _grasp.Dataset, options: Optional[_grasp.TrainOptions] = None,
                     context: Optional[_grasp.Context] = None, folds: int = 0,
                     progress: bool = True) -> _grasp.CrossValidation:
    """Context.cross_validate with a progress bar (folds=0: leave-one-out, the paper's)."""
    context = context or _grasp.Context()
    callback, close = _progress_bar(progress, "cross-validation")
    try:
        return context.cross_validate(dataset, options, folds, callback)
    finally:
        close()


def confusion_matrix(true_class, predicted_class, classes: int) -> np.ndarray:
    """counts[i, j] = views of true class i predicted as j."""
    m = np.zeros((classes, classes), dtype=np.int64)
    np.add.at(m, (np.asarray(true_class, int), np.asarray(predicted_class, int)), 1)
    return m


def _markdown_matrix(rows: Sequence[str], cols: Sequence[str], m: np.ndarray) -> str:
    out = ["| true \\ predicted | " + " | ".join(cols) + " |",
           "|---|" + "---|" * len(cols)]
    for name, row in zip(rows, m):
        out.append(f"| {name} | " + " | ".join(str(int(v)) for v in row) + " |")
    return "\n".join(out)


@dataclass
class ClassificationResult(_Result):
    """Leave-one-out classification (paper Table 2)."""
    class_names: List[str]
    confusion: np.ndarray            # (classes, classes) counts, rows = true class
    accuracy: float
    per_class_accuracy: np.ndarray
    folds: int
    svm: Dict[str, float]
    paper_accuracy: float = PAPER["leave_one_out_accuracy"]
    name = "classification"

    def to_markdown(self) -> str:
        return (f"# Leave-one-out classification ({self.folds} folds)\n\n"
                f"accuracy **{self.accuracy:.2%}** (paper Table 2: {self.paper_accuracy:.2%}); "
                f"SVM degree {self.svm['degree']}, C {self.svm['c']}, coef0 {self.svm['coef0']}\n\n"
                + _markdown_matrix(self.class_names, self.class_names, self.confusion) + "\n")


def classification(cv: _grasp.CrossValidation) -> ClassificationResult:
    """Confusion matrix and accuracy of a cross-validation."""
    n = len(cv.class_names)
    m = confusion_matrix(cv.true_class, cv.predicted_class, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        per = np.diag(m) / m.sum(axis=1)
    p = cv.params
    return ClassificationResult(list(cv.class_names), m, float(cv.accuracy), per, int(cv.folds),
                                {"degree": p.degree, "c": p.c, "coef0": p.coef0, "gamma": p.gamma})


def rotation_error(estimated, true, symmetry: int = 1) -> np.ndarray:
    """Smallest rotation (radians, in [0, π/symmetry]) between estimated and true α, counting
    rotations that map an object with `symmetry`-fold symmetry onto itself as equal (the
    library's grasp_sim_rotation_error; symmetry 0, a solid of revolution, is scored as
    asymmetric here)."""
    return np.asarray(_grasp.rotation_error(np.asarray(estimated, float), np.asarray(true, float),
                                            max(int(symmetry), 1)), float)


_GROUP = {1: "asymmetric", 2: "partially symmetric", 0: "symmetric"}


@dataclass
class RotationResult(_Result):
    """Layer 2 leave-one-out errors (paper Fig. 9), split by the objects' symmetry."""
    step: float                              # the training step, radians
    errors: Dict[str, np.ndarray]            # group -> error per view, radians
    classes: Dict[str, List[str]]            # group -> class names
    within_one_step: Dict[str, float]        # group -> share of views within one step (error < 1.5 steps: the true view or a neighbour)
    paper: Dict[str, float] = field(default_factory=lambda: dict(PAPER["rotation_within_one_step"]))
    name = "rotation"

    def to_markdown(self) -> str:
        rows = ["| symmetry | classes | views | within one step | paper |", "|---|---|---|---|---|"]
        for g, e in self.errors.items():
            paper = self.paper.get(g)
            rows.append(f"| {g} | {', '.join(self.classes[g])} | {len(e)} | "
                        f"{self.within_one_step[g]:.1%} | {'' if paper is None else f'{paper:.1%}'} |")
        return (f"# Rotation estimate, leave-one-out (step {math.degrees(self.step):.0f}°)\n\n"
                "Symmetric objects are excluded from the figures: their rotation is not "
                "observable.\n\n" + "\n".join(rows) + "\n")


def rotation_errors(cv: _grasp.CrossValidation, symmetry: Optional[Mapping[str, int]] = None,
                    step: Optional[float] = None) -> RotationResult:
    """Errors of layer 2's α per view, grouped by symmetry order (1 asymmetric, 2 partially
    symmetric, 0 symmetric). A partially symmetric object's error counts its half-turn as
    equal. ``symmetry`` maps class names to their order (None: the protocol's table,
    grasp.sim.symmetry_order: the built-ins' and the YCB scans'). ``step`` defaults to the
    smallest spacing of the training α (10° for 36 views). Within one step is the protocol's
    rule (grasp.sim.within_step: under 1.5 steps). :func:`leave_one_out` is the demo's whole
    experiment."""
    from . import sim
    names = list(cv.class_names)
    if step is None:
        alphas = np.unique(np.round(np.asarray(cv.true_alpha), 9))
        step = float(np.min(np.diff(np.concatenate([alphas, [alphas[0] + 2 * np.pi]])))) if len(alphas) > 1 else 2 * np.pi
    errors: Dict[str, list] = {}
    classes: Dict[str, list] = {}
    for cid, name in enumerate(names):
        if symmetry is not None and name not in symmetry:
            raise KeyError(f"rotation_errors: no symmetry given for class '{name}'")
        order = int(symmetry[name]) if symmetry is not None else sim.symmetry_order(name)
        group = _GROUP.get(order, f"{order}-fold symmetric")
        sel = np.asarray(cv.true_class) == cid
        e = rotation_error(np.asarray(cv.estimated_alpha)[sel], np.asarray(cv.true_alpha)[sel],
                           order if order > 0 else 1)
        errors.setdefault(group, []).append(e)
        classes.setdefault(group, []).append(name)
    errs = {g: np.concatenate(v) for g, v in errors.items()}
    within = {g: float(np.mean([sim.within_step(math.degrees(x), math.degrees(step)) for x in e])) if len(e)
              else float("nan") for g, e in errs.items()}
    return RotationResult(step, errs, classes, within)


def leave_one_out(dataset: _grasp.Dataset, options: Optional[_grasp.TrainOptions] = None, seed: int = 1,
                  view_step_deg: float = 10.0) -> dict:
    """Experiments 1 and 4 exactly as ``grasp demo`` runs them (the library's
    grasp_eval_leave_one_out): the results document {"leave_one_out": {accuracy, confusion,
    classes, paper, target}, "rotation": {step_deg, the shares within one step, counts,
    errors_deg per class, paper, target}} that results.json holds. :func:`cross_validation`,
    :func:`classification` and :func:`rotation_errors` give the same analysis as typed results
    with plots."""
    return _grasp.leave_one_out(dataset, options, seed, view_step_deg)


@dataclass
class PlacementResult(_Result):
    """Objects at random placements on the table (paper Tables 3 and 4)."""
    object_names: List[str]          # rows: the objects placed
    class_names: List[str]           # columns: the model's classes
    table: np.ndarray                # (objects, classes) counts of predicted classes
    expected: Dict[str, str]         # object -> class counted as right
    accuracy: float
    trials: List[dict]               # per trial: object, x, y, theta, distance, predicted, alpha_error, ...
    failures: int                    # trials where orient raised (no object found)
    paper_accuracy: float = PAPER["random_placements_accuracy"]
    name = "placements"

    def to_markdown(self) -> str:
        out = [f"# {self.name.replace('_', ' ').capitalize()}: {len(self.trials)} trials\n",
               f"accuracy **{self.accuracy:.2%}** (paper: {self.paper_accuracy:.2%}); "
               f"{self.failures} trials found no object\n",
               _markdown_matrix(self.object_names, self.class_names, self.table), ""]
        d = np.array([t["distance"] for t in self.trials]) if self.trials else np.zeros(0)
        ok = np.array([bool(t["correct"]) for t in self.trials], bool) if self.trials else np.zeros(0, bool)
        judged = np.array([t["correct"] is not None for t in self.trials], bool) if self.trials else ok
        d, ok = d[judged], ok[judged]
        if len(d):
            edges = np.quantile(d, [0, 1 / 3, 2 / 3, 1])
            out.append("| camera distance (m) | judged trials | accuracy |\n|---|---|---|")
            bins = np.clip(np.searchsorted(edges, d, side="right") - 1, 0, 2)
            for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
                sel = bins == k
                if not sel.any():
                    continue
                out.append(f"| {lo:.2f}–{hi:.2f} | {sel.sum()} | {ok[sel].mean():.1%} |")
        return "\n".join(out) + "\n"


def _is_sim_object(obj) -> bool:
    return not hasattr(obj, "placed")


def render_placement(obj, x: float, y: float, theta: float,
                     camera: "synthetic.Camera" = synthetic.Camera(), noise=None, seed: int = 0,
                     scene=None):
    """Render ``obj`` standing at (x, y) rotated by theta: (xyz, labels, grasp_point, scene).

    Simulator objects (grasp.sim.Object) are rendered by grasp.sim in a copy of ``scene``
    (default grasp.sim.Scene(); the returned scene holds the placed object, for the grasp
    check); synthetic ones (grasp.synthetic.SceneObject) by the ray-caster through ``camera``
    (scene None). The grasp point: on a simulator frame the protocol's (grasp.sim.grasp_point,
    where a user would click the object), on a ray-cast one grasp.synthetic.grasp_point; None
    when the object is not visible."""
    if _is_sim_object(obj):
        from . import sim
        scene = scene.copy() if scene is not None else sim.Scene()
        scene.set_object(obj, x, y, theta)
        shot = sim.render(scene, noise if noise is not None else sim.NoiseParams(), seed)
        clicked = sim.grasp_point(shot.xyz, shot.label)
        return shot.xyz, shot.label, None if clicked is None else clicked[0], scene
    o = obj.placed(x=x, y=y, theta=theta)
    noise = noise if noise is not None else synthetic.Noise(0.0015, 0.002)
    xyz, labels = synthetic.render(o, camera, synthetic.Noise(noise.sigma, noise.outliers, seed), labels=True)
    return xyz, labels, synthetic.grasp_point(xyz, o, labels), None


def placements(context: _grasp.Context, objects: Mapping[str, object],
               trials: int = 30, expected: Optional[Mapping[str, str]] = None,
               camera: "synthetic.Camera" = synthetic.Camera(), noise=None,
               x_range=None, y_range=None, seed: int = 0,
               name: str = "random_placements", paper_accuracy: Optional[float] = None,
               scene=None, progress: bool = True) -> PlacementResult:
    """Place each object `trials` times at a random (x, y, θ) on the table, render it, and
    orient at a grasp point on it (render_placement's). A trial is right when
    the predicted class is ``expected[object]`` (default: the object's own name — the
    trained-objects experiment, Table 3; give the similar trained class for novel objects, the
    association table of Table 4). Objects whose expected class is None or "" (completely
    novel ones) are placed and tabulated but not counted in the accuracy.

    ``objects`` maps names to grasp.sim.Object (rendered by the simulator, in ``scene``'s
    table and camera, default grasp.sim.Scene()) or to grasp.synthetic.SceneObject (rendered
    by the ray-caster through ``camera``). ``noise``: the renderer's noise (None: its default).
    ``x_range``, ``y_range`` (m): where objects are placed. Both None (the default) with
    simulator objects: the protocol's placements, drawn as ``grasp demo`` draws them
    (grasp.sim.TrialRunner.placed from ``seed``: the region grasp.sim.PLACEMENT_X and
    PLACEMENT_Y, a placement the camera barely sees drawn again, the grasp point where a user
    would click). Otherwise uniform draws from numpy's generator seeded with ``seed`` in the
    ranges given (the protocol's region for a range left None), the grasp point
    render_placement's.
    """
    expected = dict(expected or {n: n for n in objects})
    names = list(context.class_names)
    table = np.zeros((len(objects), len(names)), dtype=np.int64)
    records, failures = [], 0
    jobs = [(i, n, s, k) for i, (n, s) in enumerate(objects.items()) for k in range(trials)]
    if progress:
        from tqdm.auto import tqdm
        jobs = tqdm(jobs, desc=name.replace("_", " "), leave=False)
    from . import sim
    protocol = x_range is None and y_range is None and all(_is_sim_object(o) for o in objects.values())
    if protocol:  # the library's trial runner draws them, as grasp demo does
        runner = sim.TrialRunner(context, scene=scene, seed=seed, noise=noise, fit_check=False)
        eye = np.asarray((scene if scene is not None else sim.Scene()).camera.pose)[:3, 3]
    else:
        x_range = sim.PLACEMENT_X if x_range is None else x_range
        y_range = sim.PLACEMENT_Y if y_range is None else y_range
        rng = np.random.default_rng(seed)
    for i, obj_name, shape, k in jobs:
        if protocol:
            t = runner.placed(shape)
            x, y, theta = t["x"], t["y"], t["theta"]
            if not t["oriented"]:
                failures += 1
                continue
            cls, confidence, probability, alpha_g, ms = (t["class"], t["confidence"], t["class_probability"],
                                                         t["alpha_g"], t["ms_total"])
        else:
            x, y, theta = rng.uniform(*x_range), rng.uniform(*y_range), rng.uniform(0, 2 * np.pi)
            xyz, labels, p_g, sc = render_placement(shape, x, y, theta, camera, noise, seed * 100003 + i * 1009 + k,
                                                    scene)
            eye = (np.asarray(sc.camera.pose)[:3, 3] if sc is not None else np.asarray(camera.eye, float))
            try:
                if p_g is None:
                    raise _grasp_errors().NoObjectError("the object is not visible")
                r = context.orient(_grasp.Frame(xyz), p_g)
            except _grasp_errors().NoObjectError:
                failures += 1
                continue
            cls, confidence, probability, alpha_g, ms = (r.class_name, r.confidence, r.class_probability, r.alpha_g,
                                                         r.timings["total"] * 1e3)
        table[i, names.index(cls)] += 1
        records.append({"object": obj_name, "x": x, "y": y, "theta": theta,
                        "distance": float(np.linalg.norm(np.array([x, y, 0.0]) - eye)),
                        "predicted": cls, "confidence": confidence, "class_probability": probability,
                        "correct": (cls == expected[obj_name]) if expected.get(obj_name) else None,
                        "alpha_g": alpha_g, "alpha_error": float(rotation_error(alpha_g, theta)), "ms_total": ms})
    judged = [t["correct"] for t in records if t["correct"] is not None]
    acc = float(np.mean(judged)) if judged else float("nan")
    if paper_accuracy is None:
        paper_accuracy = PAPER["novel_objects_accuracy"] if any(k != v for k, v in expected.items()) \
            else PAPER["random_placements_accuracy"]
    res = PlacementResult(list(objects), names, table, expected, acc, records, failures, paper_accuracy)
    res.name = name
    return res


@dataclass
class GraspSuccessResult(_Result):
    """End-to-end grasping in the simulator (paper §IV: 81.66 % trained objects × 10
    rotations, 76.66 % similar novel, 83.33 % completely novel objects)."""
    rates: Dict[str, float]                # group -> share of successful grasps (the grasp check)
    trials: List[dict]                     # per trial: object, group, theta, class, ok, reason, ...
    failures: Dict[str, int]               # grasp-check failure reason -> count
    paper: Dict[str, float] = field(default_factory=lambda: dict(PAPER["grasp_success"]))
    # judge="physics": group -> share held in MuJoCo (trials' physics_ok, physics_reason) and
    # share closed, the paper's verdict (physics_closed, physics_closed_reason); group -> the 2x2
    # agreement of the check with held and with closed {both_hold, geometric_only, physics_only,
    # neither}
    physics_rates: Optional[Dict[str, float]] = None
    agreement: Optional[Dict[str, Dict[str, int]]] = None
    physics_closed_rates: Optional[Dict[str, float]] = None
    closed_agreement: Optional[Dict[str, Dict[str, int]]] = None
    name = "grasp_success"

    def to_markdown(self) -> str:
        phys = self.physics_rates is not None
        rows = ["| objects | trials | success | " +
                ("physics closed | physics held | agreement with closed | agreement with held | " if phys else "") +
                "paper |",
                "|---|---|---|" + ("---|---|---|---|" if phys else "") + "---|"]

        def share(a, n):
            return f"{(a['both_hold'] + a['neither']) / max(1, n):.1%}"

        for g, rate in self.rates.items():
            n = sum(t["group"] == g for t in self.trials)
            paper = self.paper.get(g)
            extra = ""
            if phys:
                extra = (f"{self.physics_closed_rates[g]:.1%} | {self.physics_rates[g]:.1%} | "
                         f"{share(self.closed_agreement[g], n)} | {share(self.agreement[g], n)} | ")
            rows.append(f"| {g} | {n} | {rate:.1%} | {extra}{'' if paper is None else f'{paper:.2%}'} |")
        fails = ", ".join(f"{k}: {v}" for k, v in sorted(self.failures.items())) or "none"
        title = "simulator grasp check" + (", and MuJoCo" if phys else "")
        return (f"# End-to-end grasp success ({title})\n\n" + "\n".join(rows) +
                f"\n\nfailures: {fails}\n")


def _group_of(obj, trained) -> str:
    """"trained" for an object of a trained class (a name the model knows), else the group its
    similar_to gives."""
    if obj.name in trained:
        return "trained"
    return "similar novel" if obj.similar_to else "completely novel"


def grasp_success(context: _grasp.Context, objects: Sequence, rotations: int = 10, seed: int = 1,
                  scene=None, hand=None, standoff: Optional[float] = None, arm=None, progress: bool = True,
                  judge: Optional[str] = None, physics_hand: str = "parallel_jaw",
                  physics_collision: str = "hull", noise=None, fit_check: bool = True,
                  runner=None) -> GraspSuccessResult:
    """The paper's end-to-end experiment in the simulator, by the library's protocol
    (grasp.sim.TrialRunner, the code ``grasp demo`` runs): each object (grasp.sim.Object) at
    (0.6, 0) m turned to ``rotations`` angles 2π(k + ½)/rotations, rendered with stereo noise;
    orient at the grasp point a user would click (the measured object pixel nearest the centre
    of the object's pixels); execute the pose as an arm moving in until contact would, stopping
    ``standoff`` metres before touching (None: grasp.sim.EXECUTE_STANDOFF); success is the
    grasp check with ``hand`` (default grasp.sim.Hand()).
    Objects are grouped as trained (of a class the context was trained on), similar novel
    (``similar_to`` set) and completely novel.
    With ``arm``, IK: a pose the arm cannot reach counts as a failure ("unreachable").
    ``judge``: "physics" also tries each oriented, reachable pose in MuJoCo
    (grasp.sim.PhysicsJudge, as ``grasp demo --judge physics``) and gives both its verdicts,
    physics_closed_rates (the paper's criterion) and physics_rates (held), each with the check's
    agreement; "geometric" the check alone; None: physics when the build has it
    (grasp.sim.HAVE_PHYSICS). ``physics_hand``: MuJoCo's hand, "parallel_jaw" (``hand``'s
    geometry, as the check) or "barrett" (``grasp demo --physics-hand barrett``);
    ``physics_collision``: "hull" or "decomposed" (``grasp demo --physics-collision``).
    The frames are rendered by ``scene``'s camera (default grasp.sim.Scene()'s) with ``noise``
    (grasp.sim.NoiseParams; None: the default), every noise seed drawn from ``seed`` as
    ``grasp demo --seed`` draws them. ``fit_check``: orient with layer 3's fit check for
    ``hand``, as ``grasp demo`` does unless --no-fit-check.

    ``runner``: run on this grasp.sim.TrialRunner instead of a new one (its scene, seed, arm,
    hand, noise, fit check and judge; the other arguments are then not used). Its generator
    continues from the experiments run on it before: the runner the random placements and the
    novel objects ran on gives ``grasp demo``'s numbers for the same model and seed."""
    from . import sim
    if runner is None:
        if judge is None:
            judge = "physics" if sim.HAVE_PHYSICS else "geometric"
        if judge not in ("physics", "geometric"):
            raise ValueError(f"judge must be 'physics' or 'geometric', not {judge!r}")
        if judge == "physics" and not sim.HAVE_PHYSICS:
            raise ValueError("judge='physics': grasp was built without the physics judge (MuJoCo not found)")
        hand = hand if hand is not None else sim.Hand()
        physics = (sim.PhysicsJudge(hand=hand, hand_model=physics_hand, collision=physics_collision)
                   if judge == "physics" else None)
        runner = sim.TrialRunner(context, scene=scene, seed=seed, arm=arm, hand=hand, noise=noise,
                                 fit_check=fit_check, physics=physics,
                                 standoff=sim.EXECUTE_STANDOFF if standoff is None else standoff)
    trained = set(context.class_names)
    groups: Dict[str, list] = {}
    for obj in objects:
        groups.setdefault(_group_of(obj, trained), []).append(obj)
    jobs = list(groups.items())
    if progress:
        from tqdm.auto import tqdm
        jobs = tqdm(jobs, desc="grasp success", leave=False)
    records, failures, docs = [], {}, {}
    for group, objs in jobs:
        doc, trials = runner.grasp_trials(objs, rotations, group=group)
        docs[group] = doc
        for t in trials:
            t["group"] = group
        records.extend(trials)
        for reason, n in doc["failures"].items():
            failures[reason] = failures.get(reason, 0) + n
    rates = {g: float(d["success"]) for g, d in docs.items()}
    if not runner.judges_physics:
        return GraspSuccessResult(rates, records, failures)
    return GraspSuccessResult(rates, records, failures,
                              physics_rates={g: float(d["physics"]["success"]) for g, d in docs.items()},
                              agreement={g: dict(d["physics"]["agreement"]) for g, d in docs.items()},
                              physics_closed_rates={g: float(d["physics"]["closed"]["success"]) for g, d in docs.items()},
                              closed_agreement={g: dict(d["physics"]["closed"]["agreement"]) for g, d in docs.items()})


def _grasp_errors():
    from . import errors
    return errors


@dataclass
class TimingResult(_Result):
    """Per-stage orient times (milliseconds) against the paper's Table 5."""
    stages: List[str]                 # Table 5 rows
    median_ms: Dict[str, float]
    p90_ms: Dict[str, float]
    paper_ms: Dict[str, float]
    calls: int
    frame_size: List[int]
    arm: str = ""
    name = "timing"

    def to_markdown(self) -> str:
        rows = ["| stage | median (ms) | 90th pct (ms) | paper (ms) |", "|---|---|---|---|"]
        for s in self.stages:
            med = self.median_ms[s]
            rows.append(f"| {s} | {'n/a' if math.isnan(med) else f'{med:.2f}'} | "
                        f"{'n/a' if math.isnan(self.p90_ms[s]) else f'{self.p90_ms[s]:.2f}'} | {self.paper_ms[s]:.1f} |")
        return (f"# Per-stage timing ({self.calls} orient calls, {self.frame_size[1]}×{self.frame_size[0]} frames)\n\n"
                "Paper: Matlab (Table 5). " + (f"IK: {self.arm}." if self.arm else "IK is n/a without an arm.")
                + "\n\n" + "\n".join(rows) + "\n")


def timing(context: _grasp.Context, scenes: Sequence, repeat: int = 5,
           arm: Optional["_grasp.ArmInterface"] = None) -> TimingResult:
    """Median and 90th percentile of each stage over ``repeat`` orient calls per scene.

    ``scenes``: (frame, grasp_point) pairs (frames as grasp.Frame or xyz arrays). The first
    call per scene warms the workspace up and is not counted. Rows follow Table 5: outlier
    removal = our preprocessing (table removal, isolation, IQR), classification = grid feature
    and SVM, wrist = layer 2, nearest neighbour = layer 3, IK (with ``arm``, e.g.
    ``grasp.Arm.open("arm_dh", {"preset": "wam7"})``; n/a without one).
    """
    samples: Dict[str, list] = {row: [] for row in PAPER_TIMING_MS}
    size = [0, 0]
    calls = 0
    for frame, p_g in scenes:
        frame = frame if isinstance(frame, _grasp.Frame) else _grasp.Frame(frame)
        size = [frame.height, frame.width]
        context.orient(frame, p_g, arm=arm)
        for _ in range(repeat):
            t = context.orient(frame, p_g, arm=arm).timings
            calls += 1
            for row, stage in _STAGE_OF_ROW.items():
                samples[row].append(t[stage] * 1e3)
    med, p90 = {}, {}
    for row, v in samples.items():
        if row == "IK" and arm is None:
            med[row] = p90[row] = float("nan")
        else:
            med[row] = float(np.median(v)) if v else float("nan")
            p90[row] = float(np.percentile(v, 90)) if v else float("nan")
    return TimingResult(list(PAPER_TIMING_MS), med, p90, dict(PAPER_TIMING_MS), calls, size,
                        repr(arm) if arm is not None else "")


# ---- 7. real captures ---------------------------------------------------------------------

def labelled_captures(folder) -> List[dict]:
    """The labelled captures of ``folder``, by name (docs/captures-format.md): sub-folders
    holding label.json (RGB-D capture folders) and FILE.pcd files beside FILE.label.json, read
    by the library's reader (``grasp eval --captures``'s). Each: {"name", "path", "label",
    "grasp_point" (None or (3,))}. grasp.InvalidArgumentError (a ValueError) when none is
    labelled or a label file is malformed (naming it: an unknown or repeated key, no "class",
    a "grasp_point" that is not 3 finite numbers)."""
    captures, _ = _grasp.labelled_captures(str(folder))
    return captures


@dataclass
class RealCapturesResult(_Result):
    """A model judged on labelled real captures (``grasp eval --captures``)."""
    class_names: List[str]           # the model's classes (columns)
    object_names: List[str]          # rows: the model's classes, then labels it was not trained on
    confusion: np.ndarray            # (rows, classes + 2) counts; the last columns: unknown, failed
    captures: List[dict]             # per capture: name, label, trained, predicted, class_probability,
                                     # confidence, time_ms (or unknown / error)
    judged: int                      # captures whose label is a trained class
    correct: int
    accuracy: float                  # correct / judged (nan when none)
    name = "real_captures"

    def to_markdown(self) -> str:
        lines = [f"# Real captures: {self.correct} of {self.judged} of trained classes right"
                 + (f" ({self.accuracy:.1%})" if self.judged else ""), "",
                 "| capture | label | predicted | probability | ms |", "|---|---|---|---|---|"]
        for c in self.captures:
            label = c["label"] + ("" if c["trained"] else " (untrained)")
            if "error" in c:
                lines.append(f"| {c['name']} | {label} | failed: {c['error']} | | |")
            elif "unknown" in c:
                lines.append(f"| {c['name']} | {label} | unknown: {c['unknown']} | | |")
            else:
                lines.append(f"| {c['name']} | {label} | {c['predicted']} | {c['class_probability']:.2f} | "
                             f"{c['time_ms']:.2f} |")
        return "\n".join(lines) + "\n\n" + _markdown_matrix(self.object_names, self.class_names + ["unknown", "failed"],
                                                          self.confusion) + "\n"


def real_captures(context: _grasp.Context, folder, progress: bool = False,
                  min_class_probability: float = 0.0) -> RealCapturesResult:
    """Judge the trained ``context`` on the labelled captures of ``folder`` (see
    :func:`labelled_captures`) by the library's experiment, the one ``grasp eval --model M
    --captures DIR`` runs: each capture is read by the camera_files driver, its object is the
    one nearest the label's grasp point or, without one, the one nearest the image centre
    (_grasp.capture_grasp_point); a capture that cannot be read or oriented is counted in the
    "failed" column with its error; with ``min_class_probability``, one refused as unlike every
    trained class in the "unknown" column; a capture taken far from the training camera is
    noted (``camera_mismatch``). :func:`grasp.plot.confusion_matrix` draws the result."""
    bar, close = _progress_bar(progress, "captures")
    try:
        doc = _grasp.real_captures(context, str(folder), min_class_probability,
                                   (lambda done, total: bar(None, done / total)) if bar else None)
    finally:
        close()
    captures = []
    for c in doc["captures"]:
        entry = {("name" if k == "capture" else k): v for k, v in c.items()}
        captures.append(entry)
    accuracy = doc["accuracy"]
    return RealCapturesResult(list(doc["classes"]), list(doc["rows"]), np.asarray(doc["confusion"], int), captures,
                              int(doc["judged"]), int(doc["correct"]), float("nan") if accuracy is None else accuracy)


# ---- calibration of class probabilities ---------------------------------------------------


@dataclass
class CalibrationResult(_Result):
    """How well class probabilities (OrientResult.class_probability) match how often the class
    is right: per bin of probability, the mean probability and the accuracy; the expected
    calibration error ECE = Σ_b (n_b / n) |accuracy_b − mean probability_b|."""
    bins: List[dict]                 # per non-empty bin: lo, hi, count, mean_probability, accuracy
    ece: float
    count: int
    accuracy: float
    mean_probability: float
    name = "calibration"

    def to_markdown(self) -> str:
        lines = [f"# Calibration: ECE {self.ece:.3f} over {self.count} predictions "
                 f"(accuracy {self.accuracy:.1%}, mean probability {self.mean_probability:.1%})", "",
                 "| probability | predictions | mean probability | accuracy |", "|---|---|---|---|"]
        for b in self.bins:
            lines.append(f"| {b['lo']:.1f}–{b['hi']:.1f} | {b['count']} | {b['mean_probability']:.3f} | "
                         f"{b['accuracy']:.3f} |")
        return "\n".join(lines) + "\n"


def calibration(probability, correct, bins: int = 10) -> CalibrationResult:
    """Reliability table and expected calibration error of predictions with ``probability``
    (each in (0, 1]) of which ``correct`` (bools) were right, in ``bins`` equal-width bins
    (a probability of exactly 1 falls in the last)."""
    p = np.asarray(probability, float)
    c = np.asarray(correct, bool)
    if p.shape != c.shape or p.ndim != 1 or p.size == 0:
        raise ValueError("calibration: probability and correct must be equal-length, non-empty 1-d sequences")
    if np.any(~np.isfinite(p)) or np.any(p < 0) or np.any(p > 1):
        raise ValueError("calibration: probabilities must lie in [0, 1] (a model without probabilities "
                         "reports -1: retrain it)")
    idx = np.minimum((p * bins).astype(int), bins - 1)
    table, ece = [], 0.0
    for b in range(bins):
        sel = idx == b
        if not sel.any():
            continue
        mp, acc = float(p[sel].mean()), float(c[sel].mean())
        table.append({"lo": b / bins, "hi": (b + 1) / bins, "count": int(sel.sum()),
                      "mean_probability": mp, "accuracy": acc})
        ece += sel.sum() / p.size * abs(acc - mp)
    return CalibrationResult(table, float(ece), int(p.size), float(c.mean()), float(p.mean()))
