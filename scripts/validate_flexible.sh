#!/usr/bin/env bash
# Validation of the paper's flexible case (docs/method.md 4.2, cases/flexible.textproto) through the
# launcher and the real services:
#   1. the case on its grid, 260 x 480 (h = 2 cm): about a minute;
#   2. the same on a grid twice as fine, 520 x 960 (h = 1 cm): about 10 minutes on 2 cores;
#   3. scripts/analyze_flexible.py on both, and a table of the event times side by side with their
#      relative difference (the aim: the same event times within a few percent).
# Not part of the tests (CI): run it by hand; docs/validation.md quotes its output.
#
# Usage: scripts/validate_flexible.sh [OUT_DIR]     (default /tmp/thinfsi_flexible)
#   env: THINFSI_BUILD_DIR (build/), FINE (1: include 520 x 960; 0 to skip), REUSE (1: keep runs
#        already in OUT_DIR), EXTRA_SET (more --set key=value arguments for both runs, e.g.
#        "--set structure.section.area=1e-3" for the paper's printed area)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "scripts/validate_flexible.sh [OUT_DIR]" "$@"
[[ ${1:-} == -* ]] && cli_unknown validate_flexible "$1"
[[ $# -le 1 ]] || cli_unknown validate_flexible "$2"
out=${1:-/tmp/thinfsi_flexible}
fine=${FINE:-1}
read -r -a extra <<<"${EXTRA_SET:-}"
mkdir -p "$out"

run() {  # tag nx ny
  local dir=$out/$1
  if [[ ${REUSE:-0} == 1 && -f $dir/flexible_report.json ]]; then
    echo "reusing $dir"
    return
  fi
  echo "running $1 ($2 x $3) into $dir"
  bash "$root/deploy/launch.sh" "$root/cases/flexible.textproto" --quiet --overwrite --out "$dir" \
    --set grid.nx="$2" --set grid.ny="$3" "${extra[@]}"
  grep -E '^ *[0-9]\. |^   ' "$dir/analysis.log" || true
}

run coarse 260 480
[[ $fine == 1 ]] && run fine 520 960

/usr/bin/python3 - "$out" "$fine" <<'EOF'
import json, os, sys
out, fine = sys.argv[1], sys.argv[2] == "1"
tags = ["coarse"] + (["fine"] if fine else [])
reps = {t: json.load(open(os.path.join(out, t, "summary.json")))["flexible"] for t in tags}
rows = [
    ("held: windward p/p_inf", lambda f: f["held"]["windward_p_over_p_inf"], "about 5"),
    ("held: leeward p/p_inf", lambda f: f["held"]["leeward_p_over_p_inf"], "about 1"),
    ("held: shock stand-off (m)", lambda f: f["held"]["standoff_m"], ""),
    ("waves meet (ms)", lambda f: f["waves_meet_ms"], "2.80"),
    ("first maximum deflection (ms)", lambda f: f["max_deflection_ms"], "3.60"),
    ("first maximum deflection (m)", lambda f: f["max_deflection_m"], ""),
    ("recoil starts (ms)", lambda f: f["recoil_starts_ms"], "3.60"),
    ("shock turns back upstream (ms)", lambda f: f["shock_turns_back_upstream_ms"], "8.40"),
    ("depth at the end (m)", lambda f: f["final"]["depth_m"], ""),
    ("max |v_S| dt / h", lambda f: f["checks"]["max_speed_dt_over_h"], "<= 1"),
    ("kinetic: max of the last 4 ms / max", lambda f: f["checks"]["kinetic_max_last_4ms_over_max"], "at rest"),
]
head = "| quantity | " + " | ".join(tags) + (" | fine vs coarse" if fine else "") + " | paper |"
print(head)
print("|" + "---|" * (head.count("|") - 1))
for name, get, paper in rows:
    v = [get(reps[t]) for t in tags]
    cells = [f"{x:.4g}" if isinstance(x, (int, float)) and x is not None else str(x) for x in v]
    diff = ""
    if fine and all(isinstance(x, (int, float)) and x for x in v):
        diff = f"{100 * (v[1] - v[0]) / abs(v[0]):+.1f} %"
    print(f"| {name} | " + " | ".join(cells) + (f" | {diff}" if fine else "") + f" | {paper} |")
EOF
