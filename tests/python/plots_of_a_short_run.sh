#!/usr/bin/env bash
# A short real run of the flexible case (65 x 120 cells, 0.5 ms held and 1 ms released, outputs
# every 0.25 ms) through deploy/launch.sh, then scripts/plot_run.py and scripts/analyze_flexible.py
# on it: each must exit 0 and write its pictures, its report and summary.json's "flexible" block.
#   plots_of_a_short_run.sh SOURCE_DIR BUILD_DIR OUT_DIR PYTHON
set -euo pipefail
root=$1 build=$2 out=$3 python=$4
rm -rf "$out"
THINFSI_BUILD_DIR=$build bash "$root/deploy/launch.sh" "$root/cases/flexible_short.textproto" \
  --quiet --no-plots --threads 1 --out "$out" \
  --set grid.nx=65 --set grid.ny=120 --set hold.max_time=0.0005 --set end_time=0.001 \
  --set output.interval=0.00025
fail() { echo "plots_of_a_short_run: $*" >&2; exit 1; }
expect() { for f in "$@"; do [[ -s $out/$f ]] || fail "no $out/$f"; done; }

"$python" "$root/scripts/plot_run.py" "$out" --gif >"$out/plot_run.log" 2>&1 \
  || { cat "$out/plot_run.log"; fail "plot_run.py failed"; }
snapshots=$(ls "$out"/fields_[0-9]*.h5 | wc -l)
pictures=$(ls "$out"/plots/pressure_t*.png | wc -l)
[[ $snapshots -ge 5 && $pictures -eq $snapshots ]] \
  || fail "$pictures pressure pictures for $snapshots snapshots"
expect plots/history.png plots/pressure.gif

"$python" "$root/scripts/analyze_flexible.py" "$out" --summary >"$out/analysis.log" 2>&1 \
  || { cat "$out/analysis.log"; fail "analyze_flexible.py failed"; }
expect flexible_report.json plots/flexible_history.png plots/flexible.gif plots/flexible_t+0.00ms.png
"$python" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
report = json.load(open(f"{out}/flexible_report.json"))
for key in ("held", "waves_meet", "max_deflection", "final_shape", "shock_track", "checks"):
    assert key in report, f"flexible_report.json has no {key}"
assert report["coupled_steps"] > 0 and report["held_steps"] > 0, report
assert report["checks"]["no_nan"] and report["checks"]["dt_b_holds"], report["checks"]
assert 0 < report["t_hold_s"] <= 0.0005 + 1e-12, report["t_hold_s"]
flexible = json.load(open(f"{out}/summary.json"))["flexible"]
assert flexible["held"]["hold_s"] == report["t_hold_s"], flexible
assert flexible["checks"]["no_nan"] is True
print(f"short run: {report['held_steps']} held and {report['coupled_steps']} coupled steps; "
      f"windward p/p_inf {report['held']['windward']:.3f}; pictures and report written")
PY
