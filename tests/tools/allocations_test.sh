#!/bin/sh
# The promise of grasp.h's grasp_orient: after the first call on a thread for a frame size, a
# call allocates no memory — without an arm, with the WAM's IK, with the fit check for a
# hand, and with the check turned on after a first call without it. Counted by grasp_bench's counting allocator (BM_Orient_Allocations); a count, not a
# timing, so it is a test. Usage: allocations_test.sh GRASP_BENCH_BINARY SCRATCH_DIR
set -u
B=$1
T=$2
rm -rf "$T"
mkdir -p "$T"
if ! "$B" --benchmark_filter='^BM_Orient_Allocations/' --benchmark_repetitions=1 --benchmark_min_time=0.05 \
    --benchmark_format=json >"$T/out.json" 2>"$T/err"; then
  echo "FAIL: grasp_bench failed:" >&2
  sed 's/^/  stderr: /' "$T/err" >&2
  exit 1
fi
/usr/bin/python3 - "$T/out.json" <<'PY'
import json, sys

runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "iteration"]
names = sorted(b["name"].split("/")[1] for b in runs)
if names != ["0", "1", "2", "3"]:
    sys.exit("FAIL: expected BM_Orient_Allocations/0 to /3, got %s" % names)
bad = [(b["name"], b["allocs_per_call"]) for b in runs if b["allocs_per_call"] != 0]
if bad:
    sys.exit("FAIL: grasp_orient allocated after its first call: %s" % bad)
print("ok: %d runs, 0 allocations per call" % len(runs))
PY
