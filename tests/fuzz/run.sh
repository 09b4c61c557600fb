#!/bin/sh
# Fuzz one target for a while and report what ran.
#   run.sh FUZZER SEED_CORPUS WORK_DIR SECONDS
# GRASP_FUZZ_SECONDS in the environment overrides SECONDS (`make fuzz SECONDS=N` sets it).
# New inputs go to WORK_DIR/corpus (the seed corpus in the source tree is only read), a crashing
# input to WORK_DIR/artifacts/ — add it to SEED_CORPUS as a regression input once it is fixed.
# Memory is a finding too: a run over 1 GB resident, or one allocation over 256 MB, is reported
# as a crash (the inputs are a few KB: nothing they describe honestly needs that much).
# Exit status: the fuzzer's (0 when nothing was found).
set -eu
fuzzer=$1 seeds=$2 work=$3 seconds=${GRASP_FUZZ_SECONDS:-$4}
mkdir -p "$work/corpus" "$work/artifacts"
log=$work/last-run.log
status=0
"$fuzzer" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=1024 -malloc_limit_mb=256 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds" >"$log" 2>&1 || status=$?
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
name=$(basename "$fuzzer")
echo "$name: ${execs:-?} executions in ${seconds} s, corpus $(ls "$work/corpus" | wc -l) files, exit $status"
if [ "$status" -ne 0 ]; then
  tail -n 60 "$log"
  echo "$name: crashing input in $work/artifacts/" >&2
fi
exit "$status"
