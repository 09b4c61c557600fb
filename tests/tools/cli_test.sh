#!/bin/sh
# The `grasp` command end to end on small inputs: simulate → train → eval → info → orient →
# segment, the quick demo (every section of results.json present), and error paths (bad flags,
# missing files → the documented exit status and a one-line reason).
# Usage: cli_test.sh GRASP_BINARY SCRATCH_DIR [DATA_DIR [commands|demo|all]] (DATA_DIR: the
# repository's data/)
# PART: "commands" every subcommand but the demos, "demo" the quick demos, "all" (default) both.
set -u
G=$1
T=$2
DATA=${3:-}
PART=${4:-all}
case "$PART" in commands | demo | all) ;; *) echo "cli_test.sh: PART must be commands, demo or all" >&2; exit 2 ;; esac
[ -f "$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd" ] ||
  { echo "cli_test.sh: DATA_DIR \"$DATA\" is not the repository's data/ folder" >&2; exit 2; }
rm -rf "$T"
mkdir -p "$T"
failures=0

# expect STATUS COMMAND...: runs COMMAND, fails the test unless it exits with STATUS.
expect() {
  want=$1
  shift
  "$@" >"$T/out" 2>"$T/err"
  got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: expected exit $want, got $got: $*" >&2
    sed 's/^/  stderr: /' "$T/err" >&2
    failures=$((failures + 1))
  fi
}
# The one-line reason of the last command mentions $1.
reason() {
  if ! grep -q -- "$1" "$T/err"; then
    echo "FAIL: stderr does not mention \"$1\":" >&2
    sed 's/^/  stderr: /' "$T/err" >&2
    failures=$((failures + 1))
  fi
}

if [ "$PART" != demo ]; then
# Usage errors: exit 2.
expect 2 "$G"
expect 2 "$G" nosuchcommand
reason "unknown command"
expect 2 "$G" train --dataset "$T/x"
reason "missing --out"
expect 2 "$G" train --dataset "$T/x" --out "$T/m" --bogus 1
reason "unknown option --bogus"
expect 2 "$G" train --dataset "$T/x" --out "$T/m" --grid abc
reason "integer"
expect 2 "$G" orient --model "$T/m" --cloud "$T/c.pcd" --point 1,2
reason "x,y,z"
expect 2 "$G" demo --arm robot
expect 2 "$G" demo --prefer-centred 40 --out "$T/never"
reason "prefer-centred is 0..32"
expect 2 "$G" demo --prefer-centred 4 --no-fit-check --out "$T/never"
reason "not with --no-fit-check"
# A trailing unknown option is unknown, not "needs a value"; repeated options and extra
# positional arguments are refused; a range names both ends.
expect 2 "$G" orient --model "$T/m" --cloud "$T/c.pcd" --point 1,2,3 --bogus
reason "unknown option --bogus"
expect 2 "$G" orient --model "$T/m" --cloud "$T/c.pcd" --point 1,2,3 --point 0,0,0
reason "point is given twice"
expect 2 "$G" info "$T/a.grasp" "$T/b.grasp"
reason "unexpected argument"
expect 2 "$G" train --dataset "$T/x" --out "$T/m" extra
reason "unexpected argument \"extra\""
expect 2 "$G" orient --model "$T/m" --cloud "$T/c.pcd" --point 1,2,3 --hand-aperture 10
reason "in (0, 10)"
expect 2 "$G" version --json=yes
reason "takes no value"
expect 0 "$G" --help
expect 0 "$G" demo --help
expect 0 "$G" version --json
grep -q '"abi": 1' "$T/out" || { echo "FAIL: version --json" >&2; failures=$((failures + 1)); }

# Failures: exit 1 with the reason.
expect 1 "$G" train --dataset "$T/missing" --out "$T/m"
reason "dataset.json"
expect 1 "$G" info "$T/missing.grasp"
reason "cannot load"
printf 'not a model' >"$T/bad.grasp"
expect 1 "$G" info "$T/bad.grasp"
reason "GRASP_E_CORRUPT"
expect 1 "$G" segment --cloud "$T/missing.pcd"
reason "does not exist"
# Paths that are not files say what they are.
expect 1 "$G" segment --cloud /dev/null
reason "is a device, FIFO or socket"
expect 1 "$G" segment --cloud "$T/$(printf '%0256d' 0).pcd"
reason "name longer than the file system allows"
expect 1 "$G" simulate --out "$T/ds" --objects nosuchobject

# simulate → train → eval → info round trip on a small dataset.
expect 0 "$G" simulate --out "$T/ds" --objects coffee_can,mug,drill --views 12 --demo-stride 2 --demo-scale 0.1
# --threads: the same dataset on one thread as on every core; out of range is a usage error.
expect 0 "$G" simulate --out "$T/ds1" --objects coffee_can,mug,drill --views 12 --demo-stride 2 --demo-scale 0.1 --threads 1
# (A save has an id of its own, in the index and the view files' names: compare the rest.)
same_dataset() {
  for d in "$1" "$2"; do
    sed -e '/"generation"/d' -e 's/[0-9a-f]\{12\}-\([0-9]\{6\}\)\.pcd/\1.pcd/g' "$d/dataset.json" >"$d.index"
    (cd "$d/views" && ls | sed 's/^[0-9a-f]\{12\}-//' && cat $(ls)) >"$d.views"
  done
  cmp -s "$1.index" "$2.index" && cmp -s "$1.views" "$2.views"
}
same_dataset "$T/ds" "$T/ds1" || { echo "FAIL: simulate --threads 1 differs from the default" >&2; failures=$((failures + 1)); }
expect 2 "$G" simulate --out "$T/ds1" --objects coffee_can --threads 999
reason "1..256"
expect 0 "$G" train --dataset "$T/ds" --out "$T/model.grasp" --json
grep -q '"classes": 3' "$T/out" || { echo "FAIL: train --json" >&2; failures=$((failures + 1)); }
expect 0 "$G" eval --dataset "$T/ds" --json
grep -q '"protocol": "leave-one-out"' "$T/out" || { echo "FAIL: eval --json" >&2; failures=$((failures + 1)); }
expect 0 "$G" eval --dataset "$T/ds" --model "$T/model.grasp"
expect 0 "$G" info "$T/model.grasp"
grep -q "3 classes" "$T/out" || { echo "FAIL: info" >&2; failures=$((failures + 1)); }
# A view whose object is not found (a bare table, added to a copy of the dataset): training
# fails naming it; --skip-unusable-views leaves it out and lists it.
cp -r "$T/ds" "$T/bare"
/usr/bin/python3 - "$T/bare" <<'PY' || { echo "FAIL: adding a bare view" >&2; failures=$((failures + 1)); }
import json, sys
folder = sys.argv[1]
d = json.load(open(folder + "/dataset.json"))
w, h = 80, 60
head = ["VERSION 0.7", "FIELDS x y z", "SIZE 4 4 4", "TYPE F F F", "COUNT 1 1 1", f"WIDTH {w}", f"HEIGHT {h}",
        "VIEWPOINT 0 0 0 1 0 0 0", f"POINTS {w * h}", "DATA ascii"]
body = [f"{0.4 + 0.005 * v:.4f} {-0.2 + 0.005 * u:.4f} 0" for v in range(h) for u in range(w)]
open(folder + "/views/bare.pcd", "w").write("\n".join(head + body) + "\n")
d["views"].append({"alpha": 0.3, "class": d["classes"][0], "file": "views/bare.pcd"})
json.dump(d, open(folder + "/dataset.json", "w"))
PY
expect 1 "$G" train --dataset "$T/bare" --out "$T/bare.grasp"
reason "α 17.188734°): only 0 points are left above the table"
expect 0 "$G" train --dataset "$T/bare" --out "$T/bare.grasp" --skip-unusable-views --json
tr -d ' \n' <"$T/out" | grep -q '"skipped_views":\[{"reason":"view[0-9]*(class' ||
  { echo "FAIL: train --skip-unusable-views does not list the view it left out" >&2; sed 's/^/  out: /' "$T/out" >&2; failures=$((failures + 1)); }

# Objects are named as users name them: YCB scans by their folder, NAME=PATH explicitly; a
# name two files would share implicitly is refused; --mesh-dir with --objects selects in it.
Y="$DATA/meshes/ycb"
expect 0 "$G" simulate --out "$T/ycb" --objects "$Y/025_mug/textured.obj,$Y/006_mustard_bottle/textured.obj" --views 2 --demo-stride 2 --demo-scale 0.02 --json
grep -q '"025_mug"' "$T/out" && grep -q '"006_mustard_bottle"' "$T/out" ||
  { echo "FAIL: YCB scans are not named by their folders" >&2; failures=$((failures + 1)); }
expect 0 "$G" simulate --out "$T/ycb" --objects "cup=$Y/025_mug/textured.obj,cup=$Y/065-d_cups/textured.obj" --views 2 --demo-stride 2 --demo-scale 0.02 --json
tr -d ' \n' <"$T/out" | grep -q '"cup":{"demonstrations":[1-9][0-9]*,"views":4}' ||
  { echo "FAIL: two meshes given one NAME are not one class" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
# The bowl is trainable by its rim; a 30 cm tray 1 cm high is not, and simulate says so.
cat >"$T/tray.obj" <<'OBJ'
v -0.15 -0.15 0
v 0.15 -0.15 0
v 0.15 0.15 0
v -0.15 0.15 0
v -0.15 -0.15 0.01
v 0.15 -0.15 0.01
v 0.15 0.15 0.01
v -0.15 0.15 0.01
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
OBJ
expect 0 "$G" simulate --out "$T/bowl" --objects "$Y/024_bowl/textured.obj,tray=$T/tray.obj" --views 2 --demo-stride 1 --demo-scale 0.05 --json
tr -d ' \n' <"$T/out" | grep -q '"024_bowl":{"demonstrations":[1-9][0-9]*,' && tr -d ' \n' <"$T/out" | grep -q '"undemonstrated":\["tray"\]' ||
  { echo "FAIL: the bowl is not demonstrated, or the tray's lack of demonstrations not reported" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
reason 'no grasp of "tray"'
expect 2 "$G" simulate --out "$T/ycb" --objects "$Y/025_mug/textured.obj,$Y/../ycb/025_mug/textured.obj"
reason 'would both be named "025_mug"'
expect 2 "$G" simulate --out "$T/ycb" --objects "=$Y/025_mug/textured.obj"
reason "is not NAME=PATH"
expect 2 "$G" simulate --out "$T/ycb" --mesh-dir "$Y" --objects 025_mug,nosuchmesh
reason "there are: 002_master_chef_can"
expect 2 "$G" simulate --out "$T/ycb" --mesh-dir "$Y" --objects builtin
reason "names meshes in that folder"
expect 2 "$G" simulate --out "$T/ycb" --mesh-dir "$Y" --objects 025_mug,025_mug
reason "named twice"
expect 2 "$G" simulate --out "$T/ycb" --objects "$Y/nosuchmesh/textured.obj"
reason "no mesh file"
expect 0 "$G" simulate --out "$T/ycb" --mesh-dir "$Y" --objects 025_mug,002_master_chef_can --views 2 --demo-stride 2 --demo-scale 0.02 --json
tr -d ' \n' <"$T/out" | grep -q '"classes":{"002_master_chef_can"' && ! grep -q '"003_cracker_box"' "$T/out" ||
  { echo "FAIL: --mesh-dir --objects does not select" >&2; failures=$((failures + 1)); }
expect 2 "$G" demo --train 025_mug,002_master_chef_can
reason "need --mesh-dir"

# A training camera like a capture's: measured from the RealSense capture, recorded by the
# dataset and the model, shown by info; a --camera file; contradictory camera options.
R="$DATA/captures/realsense_tabletop"
expect 0 "$G" simulate --out "$T/like" --objects mug,coffee_can --camera-like "$R/blue_mug" --views 2 --demo-stride 2 --demo-scale 0.05 --json
tr -d ' \n' <"$T/out" | grep -q '"camera_like":{"camera_in_object"' && grep -q '"height_above_table": 0.29' "$T/out" ||
  { echo "FAIL: simulate --camera-like does not record the capture's camera" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
grep -q '"noise": "active_stereo"' "$T/out" ||
  { echo "FAIL: simulate --camera-like an RGB-D folder does not pick the active-stereo noise" >&2; failures=$((failures + 1)); }
expect 0 "$G" simulate --out "$T/like_passive" --objects mug --camera-like "$R/blue_mug" --noise passive_stereo --views 1 --demo-scale 0 --json
grep -q '"noise": "passive_stereo"' "$T/out" ||
  { echo "FAIL: simulate --noise does not override --camera-like's model" >&2; failures=$((failures + 1)); }
expect 2 "$G" simulate --out "$T/x" --objects mug --noise kinect
reason 'no noise preset named "kinect"'
expect 2 "$G" simulate --out "$T/x" --objects mug --noise active_stereo --ideal
reason "not both"
printf '{"width": 320, "height": 240, "fx": 300, "fy": 300, "cx": 159.5, "cy": 119.5, "eye": [0.2, 0, 0.5], "target": [0.6, 0, 0.05], "baseline": 0.05}' >"$T/cam.json"
expect 0 "$G" simulate --out "$T/camfile" --objects mug,coffee_can --camera "$T/cam.json" --views 2 --demo-stride 2 --demo-scale 0.05 --json
tr -d ' \n' <"$T/out" | grep -q '"image_size":\[320,240\]' ||
  { echo "FAIL: simulate --camera does not use the file's camera" >&2; failures=$((failures + 1)); }
expect 0 "$G" train --dataset "$T/camfile" --out "$T/camfile.grasp"
expect 0 "$G" info "$T/camfile.grasp"
grep -q 'class probabilities: yes' "$T/out" || { echo "FAIL: info does not say the model has probabilities" >&2; failures=$((failures + 1)); }
grep -q 'training camera: 320x240, f 300.0 px, 0.50 m above the table' "$T/out" ||
  { echo "FAIL: info does not show the training camera" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
# Judging a model on labelled real captures: the repository's ten, and a folder of a labelled
# PCD, an unlabelled one and a bad label.
expect 0 "$G" eval --model "$T/camfile.grasp" --captures "$R" --json
tr -d ' \n' <"$T/out" | grep -q '"judged":0' && tr -d ' \n' <"$T/out" | grep -q '"rows":\["mug","coffee_can","025_mug"' ||
  { echo "FAIL: eval --captures: rows or counts" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
cp "$T/out" "$T/captures_cli.json"
PY="$(dirname "$G")/../../python"
if [ -d "$PY" ] && /usr/bin/python3 -c "import numpy" 2>/dev/null; then
  PYTHONPATH="$PY" /usr/bin/python3 - "$T/camfile.grasp" "$R" "$T/captures_cli.json" <<'PYEOF' ||
import json, sys
import grasp, grasp.eval as ev
ctx = grasp.Context()
ctx.load(sys.argv[1])
py = ev.real_captures(ctx, sys.argv[2])
cli = json.load(open(sys.argv[3]))
got = [(c["name"], c.get("predicted"), round(c.get("confidence", 0), 9)) for c in py.captures]
want = [(c["capture"], c.get("predicted"), round(c.get("confidence", 0), 9)) for c in cli["captures"]]
assert got == want, (got, want)
assert py.confusion.tolist() == cli["confusion"]
PYEOF
    { echo "FAIL: grasp.eval.real_captures differs from grasp eval --captures" >&2; failures=$((failures + 1)); }
fi
mkdir -p "$T/caps/notes"
cp "$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd" "$T/caps/mug_stereo.pcd"
cp "$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd" "$T/caps/unlabelled.pcd"
printf '{"class": "mug", "note": "the PCL stereo mug"}' >"$T/caps/mug_stereo.label.json"
expect 0 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps"
grep -q " of 1 captures of trained classes right" "$T/out" && grep -q "^mug_stereo.pcd   mug " "$T/out" ||
  { echo "FAIL: eval --captures on a labelled PCD" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
reason "unlabelled.pcd has no unlabelled.label.json: skipped"
printf '{"class": "mug", "colour": "red"}' >"$T/caps/mug_stereo.label.json"
expect 2 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps"
reason 'unknown key "colour"'
printf '{"class": "mug", "grasp_point": [0, 1]}' >"$T/caps/mug_stereo.label.json"
expect 2 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps"
reason '"grasp_point" must hold 3 finite numbers'
printf '{"class": "mug", "class": "drill"}' >"$T/caps/mug_stereo.label.json"
expect 2 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps"
reason "the key 'class' appears twice"
expect 2 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps/notes"
reason "holds no labelled capture"
# A labelled capture that cannot be read fails alone; the others are still judged.
mkdir -p "$T/caps2/broken"
printf '{"class": "mug"}' >"$T/caps2/broken/label.json"
cp -r "$R/sugar" "$T/caps2/sugar"
expect 0 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps2" --json
tr -d ' \n' <"$T/out" | grep -q '"failed":1' && grep -q '"predicted": "' "$T/out" ||
  { echo "FAIL: eval --captures stops at an unreadable capture" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
# A symlink loop among the captures is that entry's problem, listed; the others are judged.
ln -s loop "$T/caps2/loop"
expect 0 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps2"
reason "loop cannot be read: Too many levels of symbolic links"
mkdir -p "$T/caps2/looped" && ln -s label.json "$T/caps2/looped/label.json"
expect 0 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps2"
reason "looped: label.json cannot be read: Too many levels of symbolic links"
rm -rf "$T/caps2/looped"
# Every capture failed: exit 1, saying so (the document still printed with --json).
rm -rf "$T/caps3" && mkdir -p "$T/caps3/broken" && printf '{"class": "mug"}' >"$T/caps3/broken/label.json"
expect 1 "$G" eval --model "$T/camfile.grasp" --captures "$T/caps3" --json
reason "every capture of $T/caps3 failed"
tr -d ' \n' <"$T/out" | grep -q '"failed":1' ||
  { echo "FAIL: eval --captures --json prints the document when every capture failed" >&2; failures=$((failures + 1)); }
expect 2 "$G" eval --captures "$R"
reason "needs --model"
expect 2 "$G" simulate --out "$T/x" --camera-like "$R/blue_mug" --camera "$T/cam.json"
reason "not both"
printf '{"width": 320, "height": 240, "fx": 300, "fy": 300, "cx": 159.5, "cy": 119.5}' >"$T/cam_nopose.json"
expect 2 "$G" simulate --out "$T/x" --camera "$T/cam_nopose.json"
reason "give the pose"
printf '{"width": 320, "height": 240, "fx": 300, "fy": 300, "cx": 1, "cy": 1, "eye": [0,0,1], "target": [1,0,0], "zoom": 2}' >"$T/cam_bad.json"
expect 2 "$G" simulate --out "$T/x" --camera "$T/cam_bad.json"
reason 'unknown key "zoom"'

# orient through the simulated camera driver, with joints for the WAM.
expect 0 "$G" orient --model "$T/model.grasp" --camera camera_sim --camera-config '{"object": "mug", "theta": 0.5}' \
  --point 0.56,0,0.06 --arm arm_dh --arm-config '{"preset": "wam7"}' --json
grep -q '"ik_status"' "$T/out" || { echo "FAIL: orient --camera camera_sim" >&2; failures=$((failures + 1)); }
# ... with layer 3's fit check for the Barrett: the result says whether the hand fits.
expect 0 "$G" orient --model "$T/model.grasp" --camera camera_sim --camera-config '{"object": "mug", "theta": 0.5}' \
  --point 0.56,0,0.06 --hand-aperture 0.15 --hand-friction 0.5 --json
grep -q '"fit"' "$T/out" && grep -q '"tried"' "$T/out" || { echo "FAIL: orient --hand-aperture" >&2; failures=$((failures + 1)); }
expect 0 "$G" orient --model "$T/model.grasp" --camera camera_sim --camera-config '{"object": "mug", "theta": 0.5}' \
  --point 0.56,0,0.06 --hand-aperture 0.15
grep -q "fit check" "$T/out" || { echo "FAIL: orient --hand-aperture (text)" >&2; failures=$((failures + 1)); }
# The class probability, and an object below --min-probability refused as unknown (no pair's
# probability exceeds 1 − 1e-7, so 0.99999999 refuses every object).
grep -q '"class_probability": 0\.' "$T/out" || grep -q "probability 0\." "$T/out" ||
  { echo "FAIL: orient does not report the class probability" >&2; cat "$T/out" >&2; failures=$((failures + 1)); }
expect 1 "$G" orient --model "$T/model.grasp" --camera camera_sim --camera-config '{"object": "mug", "theta": 0.5}' \
  --point 0.56,0,0.06 --min-probability 0.99999999
reason "GRASP_E_UNKNOWN_OBJECT"
reason "unlike every trained class"
expect 2 "$G" orient --model "$T/model.grasp" --camera camera_sim --point 0.56,0,0.06 --min-probability 1
reason "min-probability"
expect 0 "$G" eval --model "$T/model.grasp" --captures "$DATA/captures/realsense_tabletop" --min-probability 0.99999999 --json
tr -d ' \n' <"$T/out" | grep -q '"unknown":"' ||
  { echo "FAIL: eval --captures --min-probability counts no unknown object" >&2; failures=$((failures + 1)); }
expect 2 "$G" orient --model "$T/model.grasp" --camera camera_sim --point 0.56,0,0.06 --hand-aperture -1
reason "hand-aperture"
expect 2 "$G" orient --model "$T/model.grasp" --camera camera_sim --point 0.56,0,0.06 --hand-friction 0.5
reason "needs --hand-aperture"
expect 1 "$G" segment --camera camera_sim --camera-config '{"object": "nosuchobject"}'
reason "camera_sim"

# orient and segment on a real capture (camera frame, no extrinsics).
{
  PCD="$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd"
  expect 0 "$G" segment --cloud "$PCD" --out "$T/mug.pcd" --json
  grep -q '"kept"' "$T/out" || { echo "FAIL: segment --json" >&2; failures=$((failures + 1)); }
  [ -s "$T/mug.pcd" ] || { echo "FAIL: segment --out wrote nothing" >&2; failures=$((failures + 1)); }
  expect 0 "$G" orient --model "$T/model.grasp" --cloud "$PCD" --point 0.063,0.064,0.755 --frame camera --json
  grep -q '"class"' "$T/out" || { echo "FAIL: orient --json" >&2; failures=$((failures + 1)); }
  # The model was trained for the head camera (0.70 m over the table); the capture was taken
  # from 0.53 m, 33° down: one line says so.
  grep -q "the capture's camera is unlike the training camera: .*looking 33° down (trained 45°)" "$T/err" ||
    { echo "FAIL: orient does not warn of a capture camera unlike the training one" >&2; cat "$T/err" >&2; failures=$((failures + 1)); }
  expect 2 "$G" orient --model "$T/model.grasp" --cloud "$PCD" --point 0.06,0.06,0.75 --frame base
  reason "extrinsics"
}

# An unorganized PCD (HEIGHT 1; the capture's points as a list with an extra field) is refused
# without the camera's intrinsics, saying so, and with them isolates what the capture does.
if /usr/bin/python3 -c "import numpy, PIL" 2>/dev/null; then
  CAP="$DATA/captures/realsense_tabletop/blue_mug"
  /usr/bin/python3 - "$CAP" "$T/unorganized.pcd" <<'PYEOF' || { echo "FAIL: writing an unorganized PCD" >&2; failures=$((failures + 1)); }
import json, sys
import numpy as np
from PIL import Image
cap, out = sys.argv[1:]
k = json.load(open(cap + "/intrinsics.json"))
depth = np.asarray(Image.open(cap + "/depth.png"), dtype=np.float64) * k["depth_unit_m"]
v, u = np.nonzero(depth)
z = depth[v, u]
pts = np.stack([(u - k["cx"]) * z / k["fx"], (v - k["cy"]) * z / k["fy"], z], axis=1).astype(np.float32)[::-1]
with open(out, "w") as f:
    f.write("VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n")
    f.write("WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(pts), len(pts)))
    for p in pts:
        f.write("%.9g %.9g %.9g 7\n" % tuple(p))
PYEOF
  expect 0 "$G" segment --capture "$CAP" --point 0.016,0.005,0.469 --frame camera --json
  KEPT=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['kept'])" "$T/out")
  expect 1 "$G" segment --cloud "$T/unorganized.pcd" --point 0.016,0.005,0.469 --frame camera
  reason "is an unorganized cloud"
  expect 0 "$G" segment --cloud "$T/unorganized.pcd" --intrinsics "$CAP/intrinsics.json" --point 0.016,0.005,0.469 \
    --frame camera --json
  KEPT2=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['kept'])" "$T/out")
  [ "$KEPT" -gt 1000 ] && [ "$KEPT" = "$KEPT2" ] ||
    { echo "FAIL: the unorganized capture kept $KEPT2 points, the capture $KEPT" >&2; failures=$((failures + 1)); }
  # and orients as the capture does.
  expect 0 "$G" orient --model "$T/model.grasp" --capture "$CAP" --point 0.016,0.005,0.469 --frame camera --json
  POSE=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['pose'])" "$T/out")
  expect 0 "$G" orient --model "$T/model.grasp" --cloud "$T/unorganized.pcd" --intrinsics "$CAP/intrinsics.json" \
    --point 0.016,0.005,0.469 --frame camera --json
  POSE2=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['pose'])" "$T/out")
  [ "$POSE" = "$POSE2" ] ||
    { echo "FAIL: the unorganized capture oriented to $POSE2, the capture to $POSE" >&2; failures=$((failures + 1)); }
  expect 2 "$G" segment --camera camera_sim --intrinsics "$CAP/intrinsics.json"
  reason "--intrinsics is for --cloud and --capture"
  # Isolation in clutter: the mug alone loses no more than its seam pixels to the cut.
  expect 0 "$G" segment --capture "$CAP" --point 0.016,0.005,0.469 --frame camera --concavity-angle 40 --json
  KEPT3=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['kept'])" "$T/out")
  [ "$KEPT3" -gt $((KEPT * 9 / 10)) ] ||
    { echo "FAIL: with the concavity cut the capture kept $KEPT3 points of $KEPT" >&2; failures=$((failures + 1)); }
  expect 2 "$G" segment --capture "$CAP" --concavity-angle 200
  reason "--concavity-angle is the fold angle in degrees"
fi

# teach: refused before it serves anything (the page itself: ctest web_teach_end_to_end).
{
  CAP="$DATA/captures/realsense_tabletop/blue_mug"
  expect 2 "$G" teach --capture "$CAP"
  reason "--dataset"
  expect 2 "$G" teach --dataset "$T/taught" --capture "$CAP" --cloud "$DATA/clouds/pcl/table_scene_mug_stereo_textured.pcd"
  reason "exactly one of"
  expect 2 "$G" teach --dataset "$T/taught" --capture "$CAP" --port 70000
  reason "--port"
  expect 1 "$G" teach --dataset "$T/taught" --capture "$CAP" --web-dir "$T/no-web"
  reason "three.js"
  expect 1 "$G" teach --dataset "$T/taught" --capture "$CAP" --hand no_such_hand
  reason "no_such_hand"
  [ ! -e "$T/taught" ] || { echo "FAIL: a refused grasp teach created its folder" >&2; failures=$((failures + 1)); }
}

# record, scripted, against the file camera (with the extrinsics its table implies) and the DH
# arm; the dataset it writes trains.
{
  CAP="$DATA/captures/realsense_tabletop/blue_mug"
  expect 0 "$G" segment --capture "$CAP" --json
  EXT=$(/usr/bin/python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))['working_from_frame']))" "$T/out")
  printf '{"path": "%s", "extrinsics": %s}\n' "$CAP" "$EXT" >"$T/camera.json"
  cat >"$T/record.txt" <<'SCRIPT'
# two views of the mug, demonstrations shown by moving the arm
class mug
view 0
joints 0 0.5 0 1.5 0 0.5 0
pose
joints 0.2 0.6 0 1.4 0 0.4 0
pose
view 30
joints 0 0.7 0 1.2 0 0.5 0
pose
quit
SCRIPT
  expect 0 "$G" record --camera camera_files --camera-config "$T/camera.json" --arm arm_dh \
    --arm-config '{"preset": "wam7"}' --out "$T/recorded" --script "$T/record.txt"
  expect 0 "$G" train --dataset "$T/recorded" --out "$T/recorded.grasp" --json
  grep -q '"demonstrations": 3' "$T/out" || { echo "FAIL: recorded dataset" >&2; failures=$((failures + 1)); }
  printf 'pose\n' >"$T/bad.txt"
  expect 2 "$G" record --camera camera_files --camera-config "$T/camera.json" --arm arm_dh \
    --arm-config '{"preset": "wam7"}' --out "$T/r2" --script "$T/bad.txt"
  reason "view first"
  # What was recorded before a script's error is kept, and the next run continues the folder.
  printf 'class mug\nview 60\njoints 0 0.6 0 1.3 0 0.5 0\npose\nbogus\n' >"$T/stops.txt"
  expect 2 "$G" record --camera camera_files --camera-config "$T/camera.json" --arm arm_dh \
    --arm-config '{"preset": "wam7"}' --out "$T/recorded" --script "$T/stops.txt"
  reason "unknown command"
  printf 'save\n' >"$T/save.txt"
  expect 0 "$G" record --camera camera_files --camera-config "$T/camera.json" --arm arm_dh \
    --arm-config '{"preset": "wam7"}' --out "$T/recorded" --script "$T/save.txt"
  reason "holds 3 views and 4 demonstrations"
}

fi

if [ "$PART" != commands ]; then
# The quick demo: every section present.
expect 0 "$G" demo --quick --out "$T/demo" --json
for section in training_set training leave_one_out random_placements novel_objects rotation grasp_success timing_ms; do
  grep -q "\"$section\"" "$T/demo/results.json" || { echo "FAIL: results.json lacks $section" >&2; failures=$((failures + 1)); }
done
[ -s "$T/demo/report.md" ] || { echo "FAIL: no report.md" >&2; failures=$((failures + 1)); }
grep -q '"fit_check": true' "$T/demo/results.json" || { echo "FAIL: the demo ran without the fit check" >&2; failures=$((failures + 1)); }
grep -q 'fit check for the simulated hand' "$T/demo/report.md" || { echo "FAIL: report.md does not say the fit check ran" >&2; failures=$((failures + 1)); }
# The judges: with libgrasp_physics (MuJoCo) built, every executed grasp is also tried in
# MuJoCo and the report gives its verdicts beside the check's with their agreement; without
# it the report says so. --judge geometric runs the check alone.
/usr/bin/python3 - "$T/demo/results.json" <<'PYEOF' ||
import json, sys
r = json.load(open(sys.argv[1]))
assert r["judge"] in ("physics", "geometric (built without MuJoCo)"), r["judge"]
for s in ("trained", "similar_novel", "completely_novel"):
    e = r["grasp_success"][s]
    if r["judge"] != "physics":
        assert "physics" not in e
        continue
    p = e["physics"]
    a = p["agreement"]
    assert sum(a.values()) == e["trials"] == p["trials"], (s, a)
    assert a["both_hold"] + a["geometric_only"] == e["successes"], (s, a)
    assert a["both_hold"] + a["physics_only"] == p["successes"], (s, a)
    assert sum(p["failures"].values()) == p["trials"] - p["successes"], (s, p["failures"])
    assert sum(p["per_object_successes"].values()) == p["successes"]
    # The paper's verdict beside it: closed, with its own agreement and reasons.
    c = p["closed"]
    assert sum(c["agreement"].values()) == e["trials"], (s, c)
    assert c["agreement"]["both_hold"] + c["agreement"]["physics_only"] == c["successes"], (s, c)
    assert sum(c["failures"].values()) == p["trials"] - c["successes"], (s, c["failures"])
    assert sum(c["per_object_successes"].values()) == c["successes"]
    # The first held and the first failed trial of each object, recorded: a strip and the
    # states to replay it, the same verdict as the trial counted.
    import os
    out = os.path.dirname(sys.argv[1])
    for name, recs in p["recorded"].items():
        assert 1 <= len(recs) <= 2 and len({e["held"] for e in recs}) == len(recs), (name, recs)
        for e in recs:
            assert os.path.getsize(os.path.join(out, "trials", e["png"])) > 1000
            t = json.load(open(os.path.join(out, "trials", e["json"])))
            assert t["held"] == e["held"] and t["reason"] == e["reason"], (t["reason"], e)
            assert t["closed"] == (t["closed_reason"] == "closed"), t["closed_reason"]
            assert [s["phase"] for s in t["states"]][0] == "approach" and t["states"][-1]["phase"] == "hold"
            assert len(t["states"][0]["object_pose"]) == 16 and t["states"][-1]["t"] > 1.0
    assert (p["successes"] > 0) == any(e["held"] for recs in p["recorded"].values() for e in recs)
PYEOF
  { echo "FAIL: the physics judge's figures in results.json" >&2; failures=$((failures + 1)); }
if grep -q '"judge": "physics"' "$T/demo/results.json"; then
  grep -q "## 5b. End-to-end grasps judged in physics" "$T/demo/report.md" && grep -q "| trained | " "$T/demo/report.md" &&
    grep -q "### Trials as MuJoCo ran them" "$T/demo/report.md" && grep -q "](trials/.*_held.png)" "$T/demo/report.md" &&
    grep -q "physics closed, trained objects" "$T/demo/report.md" && grep -q "physics held, trained objects" "$T/demo/report.md" ||
    { echo "FAIL: report.md lacks the physics table" >&2; failures=$((failures + 1)); }
  # Built with MuJoCo, the teacher's default is the physics filter, cheap checks first.
  grep -q '"teacher_judge": "physics"' "$T/demo/results.json" && grep -q '"physics_filter"' "$T/demo/results.json" ||
    { echo "FAIL: the demo's default teacher is not the physics filter" >&2; failures=$((failures + 1)); }
  expect 0 "$G" demo --quick --judge geometric --out "$T/demo_geo" --json
  grep -q '"judge": "geometric"' "$T/demo_geo/results.json" && ! grep -q '"agreement"' "$T/demo_geo/results.json" &&
    grep -q "Not judged in physics (\`--judge geometric\`)" "$T/demo_geo/report.md" ||
    { echo "FAIL: --judge geometric" >&2; failures=$((failures + 1)); }
else
  grep -q "built without libgrasp_physics" "$T/demo/report.md" || { echo "FAIL: report.md does not say there is no physics judge" >&2; failures=$((failures + 1)); }
  expect 2 "$G" demo --judge physics
  reason "without the physics judge"
fi
expect 2 "$G" demo --judge dice
reason "physics, both or geometric"
expect 2 "$G" demo --teacher-judge dice
reason "physics or geometric"
expect 2 "$G" demo --teacher-trials 0
reason "1..100000"
expect 2 "$G" demo --teacher-judge geometric --teacher-trials 5
reason "with --teacher-judge physics only"
expect 2 "$G" demo --physics-hand octopus
reason "jaw or barrett"
expect 2 "$G" demo --physics-collision voxels
reason "hull or decomposed"
expect 2 "$G" demo --train a,b  # --train needs --mesh-dir
reason "need --mesh-dir"
expect 2 "$G" demo --grasp-trials 0
reason "1..360"

# Over seeds: one seed given as a range reproduces the single-seed run's figures exactly (the
# quick demo above is seed 1); two seeds pool their trials with Wilson intervals.
expect 0 "$G" demo --quick --seeds 1..1 --out "$T/demo1"
/usr/bin/python3 - "$T/demo/results.json" "$T/demo1/results.json" <<'PYEOF' ||
import json, sys
def figures(path):
    r = json.load(open(path))
    for k in ("seconds", "timing_ms"):
        r.pop(k)
    r["training"].pop("seconds")
    return r
assert figures(sys.argv[1]) == figures(sys.argv[2])
PYEOF
  { echo "FAIL: demo --seeds 1..1 differs from the single-seed demo" >&2; failures=$((failures + 1)); }
expect 0 "$G" demo --quick --seeds 2,3 --out "$T/demo23"
/usr/bin/python3 - "$T/demo23/results.json" <<'PYEOF' ||
import json, sys
r = json.load(open(sys.argv[1]))
assert r["seeds"] == [2, 3] and [p["seed"] for p in r["per_seed"]] == [2, 3]
for row in r["over_seeds"]["rows"]:
    assert row["trials"] > 0 and 0 <= row["interval"][0] <= row["rate"] <= row["interval"][1] <= 1, row
    assert len(row["per_seed"]) == 2
    assert row["met"] == (row["target"] is None or row["interval"][0] >= row["target"])
g = r["over_seeds"]["rows"][5]  # grasp success, trained: the seeds' trials pooled
assert g["trials"] == sum(p["grasp_success"]["trained"]["trials"] for p in r["per_seed"])
assert r["over_seeds"]["per_object"]["grasp_success"]
for name, v in r["over_seeds"]["per_object"]["grasp_success"].items():
    assert sum(v["failures_by_layer"].values()) == v["trials"] - v["successes"], name
PYEOF
  { echo "FAIL: demo --seeds 2,3: over_seeds" >&2; failures=$((failures + 1)); }
grep -q "## Over 2 seeds (2, 3)" "$T/demo23/report.md" || { echo "FAIL: report.md has no table over the seeds" >&2; failures=$((failures + 1)); }
expect 2 "$G" demo --seed 1 --seeds 3
reason "not both"
expect 2 "$G" demo --seeds 2,2
reason "twice"
expect 2 "$G" demo --seeds 0
reason "1..100"

# The same experiments on the YCB scans of the repository's data/: a mesh that is not in the
# folder is a usage error naming what is; the quick run has every section.
{
  expect 2 "$G" demo --quick --mesh-dir "$DATA/meshes/ycb" --train 025_mug,no_such_thing --out "$T/ycb"
  reason "no mesh \"no_such_thing\""
  expect 0 "$G" demo --quick --mesh-dir "$DATA/meshes/ycb" --out "$T/ycb" --json
  for section in training_set leave_one_out random_placements novel_objects rotation grasp_success timing_ms; do
    grep -q "\"$section\"" "$T/ycb/results.json" || { echo "FAIL: YCB results.json lacks $section" >&2; failures=$((failures + 1)); }
  done
  grep -q '"035_power_drill"' "$T/ycb/results.json" || { echo "FAIL: YCB run without the drill" >&2; failures=$((failures + 1)); }
  # The folder's masses.csv (the YCB paper's masses) is what MuJoCo gives each scan.
  /usr/bin/python3 - "$T/ycb/results.json" <<'PYEOF' ||
import json, sys
r = json.load(open(sys.argv[1]))
if r["judge"] == "physics":
    m = r["grasp_success"]["trained"]["physics"]["mass_kg_per_object"]
    assert m["025_mug"] == 0.118 and m["021_bleach_cleanser"] == 1.131, m
PYEOF
    { echo "FAIL: the YCB scans were not simulated with their masses.csv" >&2; failures=$((failures + 1)); }
  # A masses.csv line that is not name,mass_kg is refused naming the file and line.
  mkdir -p "$T/masses/025_mug"
  cp "$DATA/meshes/ycb/025_mug/textured.obj" "$T/masses/025_mug/"
  printf 'name,mass_kg\n025_mug,heavy\n' >"$T/masses/masses.csv"
  expect 1 "$G" simulate --out "$T/masses_out" --mesh-dir "$T/masses" --views 2 --demo-stride 2 --demo-scale 0.02
  reason "masses.csv:2"
}

fi

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "grasp CLI: all checks passed"
