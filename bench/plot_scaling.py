#!/usr/bin/python3
"""Plot the scaling benchmarks (issue 8 §4) from grasp_bench's JSON output.

    build/bench/grasp_bench --benchmark_filter=Scale --benchmark_out=scale.json \
        --benchmark_out_format=json
    /usr/bin/python3 bench/plot_scaling.py scale.json bench/results/scaling.png

Three panels: grasp_orient time against the image size, the number of classes and the number of
demonstrations (medians of the repetitions: CPU time of the calling thread, and wall time; the
in-call preprocessing / classification wall times where the benchmark reports them).
"""
import json
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def medians(doc, family):
    """{argument: benchmark entry} for the median aggregates of BM_<family>/<argument>."""
    out = {}
    for b in doc["benchmarks"]:
        if b.get("aggregate_name", "median") != "median" or b.get("error_occurred"):
            continue
        m = re.fullmatch(r"BM_%s/(\d+)(_median)?" % family, b["name"])
        if m:
            out[int(m.group(1))] = b
    return dict(sorted(out.items()))


def ms(b, key):
    return b[key] * UNIT_MS[b.get("time_unit", "ns")]


def panel(ax, rows, x_of, xlabel, extra):
    if not rows:
        ax.text(0.5, 0.5, "no data", ha="center", transform=ax.transAxes)
        return
    xs = [x_of(k, b) for k, b in rows.items()]
    ax.plot(xs, [ms(b, "cpu_time") for b in rows.values()], "o-", label="orient, CPU")
    ax.plot(xs, [ms(b, "real_time") for b in rows.values()], "s--", label="orient, wall")
    for key, label in extra:
        if all(key in b for b in rows.values()):
            ax.plot(xs, [b[key] / 1e3 for b in rows.values()], "^:", label=label)
    ax.set_ylim(bottom=0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("ms per grasp_orient")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    doc = json.load(open(sys.argv[1]))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    stages = [("us_preprocess", "preprocessing (wall, in-call)"), ("us_classify", "classification (wall, in-call)")]
    panel(axes[0], medians(doc, "Scale_ImageSize"), lambda k, b: b.get("pixels", k * k * 3 / 4) / 1e6,
          "image size, megapixels (320x240 ... 1280x960)", stages)
    panel(axes[1], medians(doc, "Scale_Classes"), lambda k, b: k, "classes (36 views each)", stages[1:])
    panel(axes[2], medians(doc, "Scale_Demonstrations"), lambda k, b: b.get("demonstrations", k * 24004) / 1e3,
          "demonstrations, thousands", [])
    ctx = doc.get("context", {})
    load = ctx.get("load_avg") or ["?"]
    fig.suptitle("grasp_orient scaling, medians (%s; 1-minute load average %s on %s CPUs)"
                 % (ctx.get("date", "?"), load[0] if isinstance(load[0], str) else "%.1f" % load[0],
                    ctx.get("num_cpus", "?")), fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    print("wrote", sys.argv[2])


if __name__ == "__main__":
    main()
