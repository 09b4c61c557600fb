"""Figures of the paper's experiments (matplotlib, no display needed).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot, so it works
under any backend, in scripts, tests and CI (Agg) as in notebooks. Pass ``ax`` to draw into an
existing axes instead. :func:`show` displays a figure in a notebook; :func:`save` writes a PNG.
"""

from __future__ import annotations

import io
import math
from typing import Optional, Sequence

import numpy as np
from matplotlib.figure import Figure

__all__ = ["confusion_matrix", "rotation_error_histogram", "timing_bars", "grasp_success_bars", "approach",
           "gripper_lines", "sweep", "save", "to_png", "show"]


def _axes(ax, figsize, projection=None):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot(projection=projection)


def confusion_matrix(result, ax=None, normalize: bool = True, title: Optional[str] = None) -> Figure:
    """Confusion matrix (eval.ClassificationResult, eval.RealCapturesResult) or association table
    (eval.PlacementResult): rows the true objects, columns the predicted classes; normalised
    per row by default."""
    m = np.asarray(result.confusion if hasattr(result, "confusion") else result.table, float)
    rows = list(getattr(result, "object_names", None) or result.class_names)
    cols = list(result.class_names)
    if m.shape[1] == len(cols) + 2:  # eval.RealCapturesResult: refused as unknown, and failed
        cols += ["unknown", "failed"]
    fig, ax = _axes(ax, (1.2 + 0.75 * len(cols), 1.0 + 0.6 * len(rows)))
    shown = m / np.maximum(m.sum(axis=1, keepdims=True), 1) if normalize else m
    im = ax.imshow(shown, cmap="Blues", vmin=0, vmax=1 if normalize else max(shown.max(), 1))
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            ax.text(j, i, f"{int(m[i, j])}", ha="center", va="center",
                    color="white" if shown[i, j] > 0.6 * (1 if normalize else shown.max()) else "black")
    ax.set_xticks(range(len(cols)), cols, rotation=45, ha="right")
    ax.set_yticks(range(len(rows)), rows)
    ax.set_xlabel("predicted class")
    ax.set_ylabel("object")
    acc = getattr(result, "accuracy", float("nan"))
    paper = getattr(result, "paper_accuracy", None)
    ax.set_title(title or f"accuracy {acc:.1%}" + (f" (paper {paper:.1%})" if paper else ""))
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    return fig


def rotation_error_histogram(result, ax=None, max_steps: Optional[int] = None) -> Figure:
    """Histogram of layer 2's errors in training steps, one series per symmetry group
    (eval.RotationResult); the paper's within-one-step figures in the legend."""
    fig, ax = _axes(ax, (6.5, 3.6))
    groups = [g for g in result.errors if g != "symmetric"] or list(result.errors)
    steps = {g: np.rint(np.asarray(result.errors[g]) / result.step).astype(int) for g in groups}
    top = max_steps if max_steps is not None else max([int(s.max()) if len(s) else 0 for s in steps.values()] + [3])
    bins = np.arange(top + 2) - 0.5
    width = 0.8 / max(len(groups), 1)
    for k, g in enumerate(groups):
        counts, _ = np.histogram(np.minimum(steps[g], top), bins=bins)
        share = counts / max(len(steps[g]), 1)
        paper = result.paper.get(g)
        label = f"{g}: {result.within_one_step[g]:.0%} within one step" + \
            (f" (paper {paper:.1%})" if paper is not None else "")
        ax.bar(np.arange(top + 1) + (k - (len(groups) - 1) / 2) * width, share, width, label=label)
    ax.set_xticks(range(top + 1), [f"{i}" if i < top or max_steps is None else f"≥{i}" for i in range(top + 1)])
    ax.set_xlabel(f"rotation error (steps of {math.degrees(result.step):.0f}°)")
    ax.set_ylabel("share of views")
    ax.legend(fontsize="small")
    ax.set_title("Rotation estimate, leave-one-out")
    return fig


def timing_bars(result, ax=None, log: bool = True) -> Figure:
    """Median per-stage time (eval.TimingResult) beside the paper's Table 5 (ms)."""
    fig, ax = _axes(ax, (7.0, 3.6))
    stages = list(result.stages)
    ours = np.array([result.median_ms[s] for s in stages], float)
    paper = np.array([result.paper_ms[s] for s in stages], float)
    x = np.arange(len(stages))
    ax.bar(x - 0.2, paper, 0.4, label="paper (Matlab, Table 5)", color="0.6")
    bars = ax.bar(x + 0.2, np.nan_to_num(ours, nan=0.0), 0.4, label="grasp (C++)", color="C0")
    for b, v in zip(bars, ours):
        ax.annotate("n/a" if math.isnan(v) else f"{v:.2g}", (b.get_x() + b.get_width() / 2, max(b.get_height(), 1e-3)),
                    ha="center", va="bottom", fontsize="x-small")
    if log:
        ax.set_yscale("log")
    ax.set_xticks(x, stages, rotation=20, ha="right")
    ax.set_ylabel("milliseconds")
    ax.legend(fontsize="small")
    ax.set_title(f"Per-stage time, median of {result.calls} calls")
    return fig


def grasp_success_bars(result, ax=None) -> Figure:
    """Grasp success per object group (eval.GraspSuccessResult) beside the paper's rates."""
    fig, ax = _axes(ax, (6.0, 3.4))
    groups = list(result.rates)
    x = np.arange(len(groups))
    paper = [result.paper.get(g, np.nan) for g in groups]
    ax.bar(x - 0.2, np.nan_to_num(paper, nan=0.0), 0.4, label="paper", color="0.6")
    ax.bar(x + 0.2, [result.rates[g] for g in groups], 0.4, label="grasp (simulated)", color="C2")
    ax.set_xticks(x, groups)
    ax.set_ylim(0, 1)
    ax.set_ylabel("successful grasps")
    ax.legend(fontsize="small")
    ax.set_title("End-to-end grasp success")
    return fig


def reliability(result, ax=None, label: Optional[str] = None) -> Figure:
    """Reliability diagram of an eval.CalibrationResult: accuracy against mean probability
    per bin (marker area by count), the diagonal of perfect calibration, the ECE."""
    fig, ax = _axes(ax, (4.5, 4.5))
    mp = [b["mean_probability"] for b in result.bins]
    acc = [b["accuracy"] for b in result.bins]
    n = np.array([b["count"] for b in result.bins], float)
    ax.plot([0, 1], [0, 1], color="0.6", lw=1, ls="--")
    ax.plot(mp, acc, "-", color="C0", lw=1)
    ax.scatter(mp, acc, s=20 + 200 * n / max(n.max(), 1), color="C0", zorder=3,
               label=(label + ", " if label else "") + f"ECE {result.ece:.3f}")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel("class probability (bin mean)")
    ax.set_ylabel("accuracy")
    ax.legend(loc="upper left")
    return fig


def sweep(table, metric, x: str, hue: Optional[str] = None, ax=None, title: Optional[str] = None,
          logx: bool = False) -> Figure:
    """A metric of a sweep (grasp.sweep.run_sweep's table: a DataFrame or a list of dicts)
    against one swept parameter ``x``, one line per value of a second one ``hue``: the mean
    over the runs that share the point (e.g. seeds), and their range as a band. ``metric``:
    a column, or several (a list or "a,b"), one line each. ``logx``: a logarithmic x axis."""
    metrics = metric.split(",") if isinstance(metric, str) else list(metric)
    rows = table.to_dict("records") if hasattr(table, "to_dict") else list(table)
    for key in metrics + [x] + ([hue] if hue else []):
        if not rows or key not in rows[0]:
            known = ", ".join(rows[0]) if rows else "none: the table is empty"
            raise KeyError(f"the sweep's table has no column '{key}' (columns: {known})")
    fig, ax = _axes(ax, (5.0, 3.4))
    groups = sorted({r[hue] for r in rows}, key=str) if hue else [None]
    for m in metrics:
        for g in groups:
            points = {}
            for r in rows:
                if (hue is None or r[hue] == g) and r[m] is not None and not (
                        isinstance(r[m], float) and math.isnan(r[m])):
                    points.setdefault(r[x], []).append(float(r[m]))
            xs = sorted(points)
            if not xs:
                continue
            parts = ([m.replace("_", " ")] if len(metrics) > 1 else []) + ([f"{hue} = {g}"] if hue else [])
            mean = [np.mean(points[v]) for v in xs]
            ax.plot(xs, mean, marker="o", label=", ".join(parts) or None)
            if any(len(points[v]) > 1 for v in xs):
                ax.fill_between(xs, [min(points[v]) for v in xs], [max(points[v]) for v in xs], alpha=0.2)
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel(metrics[0].replace("_", " ") if len(metrics) == 1 else "")
    if hue or len(metrics) > 1:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(title or f"{' and '.join(m.replace('_', ' ') for m in metrics)} against {x}")
    return fig


def gripper_lines(pose, width: float = 0.08, depth: float = 0.05, standoff: float = 0.0) -> np.ndarray:
    """Polylines of a parallel-jaw gripper at `pose` (4×4; tool z = approach, y = closing), its
    fingertips at the pose's origin: (segments, 2, 3) in the pose's parent frame."""
    t = np.asarray(pose, float)
    o, y, z = t[:3, 3] - standoff * t[:3, 2], t[:3, 1], t[:3, 2]
    tip_l, tip_r = o + 0.5 * width * y, o - 0.5 * width * y
    base_l, base_r = tip_l - depth * z, tip_r - depth * z
    palm = o - depth * z
    wrist = palm - 0.6 * depth * z
    return np.array([[tip_l, base_l], [tip_r, base_r], [base_l, base_r], [palm, wrist]])


def approach(frame, result, preprocess=None, rgb=None, width: float = 0.08) -> Figure:
    """A frame with the isolated object and the chosen approach drawn as a gripper.

    Left: the image (rgb if available, else depth) with the object mask (a
    grasp.PreprocessResult, optional) overlaid. Right: the object's points in 3D with the
    gripper at ``result.pose`` (an OrientResult, or a 4×4 pose) and p_g.
    """
    xyz = frame.xyz if hasattr(frame, "xyz") else np.asarray(frame)
    rgb = rgb if rgb is not None else getattr(frame, "rgb", None)
    pose = np.asarray(result.pose if hasattr(result, "pose") else result, float)
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax = fig.add_subplot(1, 2, 1)
    if rgb is not None:
        ax.imshow(np.asarray(rgb))
    else:
        z = np.linalg.norm(np.asarray(xyz, float), axis=2)
        ax.imshow(z, cmap="viridis")
    if preprocess is not None:
        overlay = np.zeros(preprocess.mask.shape + (4,))
        overlay[preprocess.mask] = (1.0, 0.2, 0.1, 0.55)
        ax.imshow(overlay)
        u0, v0, u1, v1 = [int(b) for b in preprocess.bbox]
        ax.add_patch(_rect(u0, v0, u1, v1))
    ax.set_title("isolated object" if preprocess is not None else "frame")
    ax.set_axis_off()

    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    if preprocess is not None:
        pts = np.asarray(preprocess.points, float)
    else:
        pts = np.asarray(xyz, float).reshape(-1, 3)
        pts = pts[np.isfinite(pts).all(axis=1)]
    if len(pts) > 4000:
        pts = pts[np.random.default_rng(0).choice(len(pts), 4000, replace=False)]
    ax3.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=1, c=pts[:, 2], cmap="viridis")
    for seg in gripper_lines(pose, width=width):
        ax3.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="C3", linewidth=2.5)
    p = pose[:3, 3]
    ax3.scatter([p[0]], [p[1]], [p[2]], color="C3", s=30, marker="x")
    everything = np.vstack([pts, gripper_lines(pose, width=width).reshape(-1, 3)])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-3)
    ax3.set_xlim(c[0] - r, c[0] + r)
    ax3.set_ylim(c[1] - r, c[1] + r)
    ax3.set_zlim(c[2] - r, c[2] + r)
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    name = getattr(result, "class_name", None)
    ax3.set_title(f"approach: class '{name}', α_g {math.degrees(result.alpha_g):.0f}°" if name else "approach")
    return fig


def _rect(u0, v0, u1, v1):
    from matplotlib.patches import Rectangle
    return Rectangle((u0 - 0.5, v0 - 0.5), u1 - u0 + 1, v1 - v0 + 1, fill=False, edgecolor="yellow", linewidth=1)


def to_png(fig: Figure, dpi: int = 100) -> bytes:
    """The figure rendered as PNG bytes (Agg)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def save(fig: Figure, path, dpi: int = 100):
    """Write the figure as PNG."""
    with open(path, "wb") as f:
        f.write(to_png(fig, dpi))


def show(fig: Figure, dpi: int = 100):
    """Display the figure in a notebook (as a PNG); prints nothing elsewhere."""
    try:
        from IPython.display import Image, display
    except ImportError:
        return
    display(Image(to_png(fig, dpi)))
