#!/usr/bin/env bash
# The cost model of docs/performance.md ("Scaling") for the flexible rod as it moves: each output
# of a run's rod (RUN_DIR/out_NNNNN.structure.csv, the nodes in metres) put on the 10^8-cell grid
# of the paper's domain, each rank's band window built by the ghost fluid's code
# (build/bin/bench_band_windows), and the slowest rank's step from bench/mpi/cost_model.py
# --windows, with the model's costs a cell and with the times bench_band_windows measured, the
# costs a cell (the compute, the corrected residuals) measured in the same run
# (bench/mpi/calibrate.py, into OUT/costs.json).
#
#   bench/mpi/flexible_windows.sh RUN_DIR [PxQ ...]     (default process grid 2x512)
#   Environment: THINFSI_BUILD_DIR (default build/), OUT (default a temporary folder: the CSVs),
#   COSTS (a calibrate.py output to take instead of calibrating: to compare two builds in one go)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
run=${1:?usage: flexible_windows.sh RUN_DIR [PxQ ...]}
shift
grids=("${@:-2x512}")
bin=${THINFSI_BUILD_DIR:-$root/build}/bin/bench_band_windows
[[ -x $bin ]] || { echo "flexible_windows: no $bin (cmake --build build --target bench_band_windows)" >&2; exit 2; }
shopt -s nullglob
outputs=("$run"/out_*.structure.csv)
[[ ${#outputs[@]} -gt 0 ]] || { echo "flexible_windows: no out_*.structure.csv in $run" >&2; exit 2; }
out=${OUT:-$(mktemp -d "${TMPDIR:-/tmp}/thinfsi_windows_XXXX")}
mkdir -p "$out"
csvs=()
for grid in "${grids[@]}"; do
  for f in "${outputs[@]}"; do
    t=$(sed -n '1s/^# t = \([^,]*\),.*/\1/p' "$f")
    csv=$out/${grid}_t$(printf '%.4f' "${t:-0}").csv
    "$bin" --process-grid "$grid" --rod "$f" --repeats 3 >"$csv"
    csvs+=("$csv")
  done
done
# The costs a cell measured now, beside the windows' times, so that the compute and the band of a
# rank come from the same state of the machine (a VM's speed drifts by tens of percent).
if [[ -n ${COSTS:-} ]]; then
  cp "$COSTS" "$out/costs.json"
else
  THINFSI_BUILD_DIR=${THINFSI_BUILD_DIR:-$root/build} \
    /usr/bin/python3 "$root/bench/mpi/calibrate.py" >"$out/costs.json"
fi
echo "model costs a cell:"
/usr/bin/python3 "$root/bench/mpi/cost_model.py" --windows "${csvs[@]}" --costs "$out/costs.json"
echo "measured band times ($(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)):"
/usr/bin/python3 "$root/bench/mpi/cost_model.py" --windows "${csvs[@]}" --times \
  --costs "$out/costs.json"
