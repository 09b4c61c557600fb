#!/bin/sh
# `grasp bench` on the quick set: --json prints one JSON document on stdout holding every
# headline field (numbers; times and sizes finite and positive; the counts consistent), progress
# goes to stderr, the text form names every figure, and bad flags exit 2. No timing is asserted.
# Usage: bench_test.sh GRASP_BINARY SCRATCH_DIR
set -u
G=$1
T=$2
rm -rf "$T"
mkdir -p "$T"
failures=0

if ! "$G" bench --quick --json >"$T/out.json" 2>"$T/err"; then
  echo "FAIL: grasp bench --quick --json failed:" >&2
  sed 's/^/  stderr: /' "$T/err" >&2
  exit 1
fi
grep -q "grasp bench:" "$T/err" || { echo "FAIL: no progress on stderr" >&2; failures=$((failures + 1)); }
/usr/bin/python3 - "$T/out.json" <<'PY' || failures=$((failures + 1))
import json, math, sys

doc = json.load(open(sys.argv[1]))  # the whole of stdout: one document
positive = [
    "dataset.views", "dataset.demonstrations", "dataset.classes", "dataset.generate_s",
    "train.wall_s", "train.cpu_s", "train.support_vectors", "train.svm_degree", "train.svm_c",
    "model_load.bytes", "model_load.wall_ms", "model_load.cpu_ms", "model_load.runs",
    "orient.frames", "orient.width", "orient.height", "orient.wall_ms", "orient.cpu_ms", "orient.runs",
    "orient.stages_wall_ms.preprocess", "orient.stages_wall_ms.classify",
    "orient.stages_wall_ms.rotation", "orient.stages_wall_ms.approach",
    "memory_pass.wall_ms", "memory_pass.cpu_ms", "memory_pass.runs", "memory_pass.bytes",
    "ratio_to_memory_pass.wall", "ratio_to_memory_pass.cpu",
    "paper_ms", "speedup_vs_paper.wall", "speedup_vs_paper.cpu", "machine.cpus",
]
numbers = ["train.cv_accuracy", "orient.classified_correctly",
           "machine.load_average_1m_before", "machine.load_average_1m_after"]
bad = []

def get(path):
    v = doc
    for k in path.split("."):
        if not isinstance(v, dict) or k not in v:
            return None
        v = v[k]
    return v

for path in positive + numbers:
    v = get(path)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        bad.append(f"{path} = {v!r} is not a finite number")
    elif path in positive and not v > 0:
        bad.append(f"{path} = {v!r} is not positive")
if doc.get("quick") is not True:
    bad.append("quick is not true")
if not bad:
    if get("dataset.classes") != 6:
        bad.append("the quick set does not have the six training objects")
    if get("orient.frames") != 6 or get("orient.width") != 640 or get("orient.height") != 480:
        bad.append("orient did not run on six 640x480 frames")
    if get("orient.runs") != get("memory_pass.runs") or get("orient.runs") < get("orient.frames"):
        bad.append("orient and memory-pass runs differ")
    if get("memory_pass.bytes") != 640 * 480 * 3 * 4:
        bad.append("the memory pass did not cover one frame's floats")
    if not 0 <= get("orient.classified_correctly") <= get("orient.frames"):
        bad.append("classified_correctly out of range")
    if not 0 < get("train.cv_accuracy") <= 1:
        bad.append("cv_accuracy out of (0, 1]")
for b in bad:
    print("FAIL: grasp bench --json:", b, file=sys.stderr)
sys.exit(1 if bad else 0)
PY

if "$G" bench --quick --calls 1 --loads 1 >"$T/out.txt" 2>"$T/err"; then
  for word in "grasp_train" "model load" "grasp_orient" "stages" "memory pass" "load average"; do
    grep -q "$word" "$T/out.txt" || { echo "FAIL: the text output does not mention \"$word\"" >&2; failures=$((failures + 1)); }
  done
else
  echo "FAIL: grasp bench --quick failed" >&2
  sed 's/^/  stderr: /' "$T/err" >&2
  failures=$((failures + 1))
fi

"$G" bench --no-such-flag >/dev/null 2>&1
[ $? = 2 ] || { echo "FAIL: an unknown flag does not exit 2" >&2; failures=$((failures + 1)); }
"$G" bench --calls 0 >/dev/null 2>&1
[ $? = 2 ] || { echo "FAIL: --calls 0 does not exit 2" >&2; failures=$((failures + 1)); }

[ "$failures" = 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "grasp bench: all checks passed"
