#!/bin/sh
# grasp teach end to end (ctest web_teach_end_to_end): the browser test (web/test/teach_test.mjs:
# Debian's chromium, headless, driven by puppeteer-core) teaches the blue mug of a real RealSense
# capture, a second session continues the folder with the cracker box through the page's HTTP
# API, and the taught dataset trains a model that orients the mug and is judged on the labelled
# captures (grasp eval --captures).
#
# usage: teach_test.sh GRASP_TOOL WEB_DIR DATA_DIR [SCREENSHOT.png]
set -eu
G=$1 WEB=$2 DATA=$3 SHOT=${4:-}
CAPS="$DATA/captures/realsense_tabletop"
if ! command -v node >/dev/null 2>&1 || [ ! -x "${GRASP_CHROMIUM:-/usr/bin/chromium}" ]; then
  echo "skipped: node or chromium is missing (scripts/install-deps installs chromium; node comes with the machine)"
  exit 77
fi
[ -d "$WEB/node_modules/puppeteer-core" ] && [ -d "$WEB/node_modules/three" ] ||
  { echo "FAIL: $WEB/node_modules lacks three or puppeteer-core: run scripts/install-deps (npm ci)"; exit 1; }
T=$(mktemp -d)
trap 'kill $TEACH 2>/dev/null || true; rm -rf "$T"' EXIT
TEACH=
node "$WEB/test/teach_test.mjs" "$G" "$CAPS/blue_mug" "$T" $SHOT

# A second session on the same folder: it resumes it; the cracker box through the HTTP API.
"$G" teach --dataset "$T/taught" --capture "$CAPS/cheezit" >"$T/teach.out" 2>"$T/teach.err" &
TEACH=$!
for i in $(seq 100); do grep -q 'http://127.0.0.1:' "$T/teach.out" && break; sleep 0.1; done
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$T/teach.out")
/usr/bin/python3 - "$URL" <<'PY'
import json, sys, urllib.error, urllib.request
url = sys.argv[1]
def post(path, body):
    req = urllib.request.Request(url + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    return json.load(urllib.request.urlopen(req))
state = json.load(urllib.request.urlopen(url + "api/state"))
assert state["demonstrations"] == 3 and len(state["views"]) == 1, state  # the first session's, resumed
# Only this machine's pages: a POST that is not JSON (what another origin's page may send
# without asking) and a request naming another host (DNS rebinding) are refused, nothing changed.
def refused(path, data, headers):
    try:
        urllib.request.urlopen(urllib.request.Request(url + path, data=data, headers=headers))
    except urllib.error.HTTPError as e:
        return e.code == 403
    return False
assert refused("api/undo", b"{}", {"Content-Type": "text/plain"})
assert refused("api/state", None, {"Host": "attacker.example:80"})
assert json.load(urllib.request.urlopen(url + "api/state"))["demonstrations"] == 3
post("api/capture", {"class": "003_cracker_box", "alpha_deg": 0})
# A top grasp over the middle of what stands on the table.
import struct
raw = urllib.request.urlopen(url + "api/points").read()
pts = [struct.unpack_from("<3f", raw, 24 * i) for i in range(len(raw) // 24)]
above = [p for p in pts if 0.015 < p[2] < 0.6]
x = sum(p[0] for p in above) / len(above); y = sum(p[1] for p in above) / len(above)
top = max(p[2] for p in above)
for dy in (-0.02, 0.0, 0.02):
    post("api/record", {"pose": [-1, 0, 0, x, 0, 1, 0, y + dy, 0, 0, -1, top + 0.02, 0, 0, 0, 1]})
saved = post("api/save", {})
assert saved["views"] == 2 and saved["demonstrations"] == 6, saved
PY
kill -INT $TEACH
wait $TEACH
TEACH=

# The taught folder trains; the model orients the mug in its capture and is judged on the
# labelled captures.
"$G" train --dataset "$T/taught" --out "$T/taught.grasp" --degree 2 --c 10 --coef0 1 >/dev/null
"$G" segment --capture "$CAPS/blue_mug" --json >"$T/segment.json"
P=$(/usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['object_mean']; print('%.6f,%.6f,%.6f' % tuple(m))" "$T/segment.json")
"$G" orient --model "$T/taught.grasp" --capture "$CAPS/blue_mug" --point "$P" --frame camera --json >"$T/orient.json"
/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['class'] == '025_mug', r" "$T/orient.json"
"$G" eval --model "$T/taught.grasp" --captures "$CAPS" --json >"$T/eval.json"
/usr/bin/python3 - "$T/eval.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
rows = {r["capture"].rstrip("/").split("/")[-1]: r for r in doc["captures"]}
for name, cls in (("blue_mug", "025_mug"), ("cheezit", "003_cracker_box")):
    assert rows[name]["predicted"] == cls, (name, rows[name])
print("eval --captures: %d judged, accuracy %.2f" % (doc["judged"], doc["accuracy"]))
PY
echo PASS
