#!/usr/bin/env bash
# summary_quotes.sh fluid FLUID_RUN CASE SCRATCH PYTHON
# summary_quotes.sh coupled BUILD_DIR CASE SCRATCH PYTHON
# A short run of CASE (fluid_run, or deploy/launch.sh for a coupled case) copied to a path that
# holds quotes and backslashes (a case name may not: it names the output folder); its summary.json
# must parse as JSON and give back the path exactly.
set -euo pipefail
mode=$1 program=$2 case_file=$3 scratch=$4 python=$5
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dir=$scratch/summary_quotes_$mode
rm -rf "$dir"
odd="$dir/a \"quoted\" \\back\\slash"
mkdir -p "$odd"
cp "$case_file" "$odd/case.textproto"
if [[ $mode == fluid ]]; then
  "$program" "$odd/case.textproto" --quiet --set grid.nx=20 --set stop.end_time=0.01 \
    --out "$odd/out"
  ended=end_time
else
  THINFSI_BUILD_DIR=$program bash "$root/deploy/launch.sh" "$odd/case.textproto" --quiet \
    --no-plots --max-steps 2 --threads 1 --out "$odd/out"
  ended=max_steps
fi
"$python" - "$odd/out/summary.json" "$odd/case.textproto" "$ended" <<'PY'
import json, sys
path, case_file, ended = sys.argv[1:4]
with open(path) as f:
    s = json.load(f)
assert s["case_file"] == case_file, (s["case_file"], case_file)
assert s["ended_by"] == ended, s["ended_by"]
assert isinstance(s["steps"], int) and s["steps"] > 0, s["steps"]
print("summary.json parses; case_file", json.dumps(s["case_file"]))
PY
rm -rf "$dir"
