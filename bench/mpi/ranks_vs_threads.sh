#!/usr/bin/env bash
# Wall time per coupled step of the fluid service in four placements, run alternately (the
# machine's speed drifts): one process (no mpirun, today's program), mpirun with 1 rank,
# 2 ranks x 1 thread, and 1 rank x 2 threads; and the per-stage cost of the exchanges that each
# rank reports in fluid.log. Results: docs/performance.md, "Scaling".
#
#   bench/mpi/ranks_vs_threads.sh [CASE] [STEPS] [ROUNDS]
#     default: cases/flexible.textproto (260 x 480), 40 held steps, 3 rounds
#   Environment: PLACEMENTS (default "process_1x1 mpirun_1x1 ranks_2x1 ranks_1x2": which, in
#   that order each round), PIN (a command put before each run, e.g. "taskset -c 1" to compare
#   the one-core placements on one pinned core)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
case_file=${1:-$root/cases/flexible.textproto}
steps=${2:-40}
rounds=${3:-3}
scratch=$(mktemp -d "${TMPDIR:-/tmp}/thinfsi_scaling_$$_XXXX")
trap 'rm -rf "$scratch"' EXIT
export OMP_WAIT_POLICY=PASSIVE
# The held phase of the case, ended after $steps steps; the coupled phase not at all.
sets=(--set hold.max_steps="$steps" --set hold.max_time=1 --set hold.tolerance=0 --no-plots --quiet
      --max-steps 1 --set output.interval=1)
per_step() {  # mean of step_seconds over the held steps of a run folder, in ms
  /usr/bin/python3 - "$1/history.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["phase"] == "held"]
rows = rows[2:]  # the first steps build the band and warm the caches
print(f"{1e3 * sum(float(r['step_seconds']) for r in rows) / len(rows):.2f}")
PY
}
declare -A runs=(
  [process_1x1]="--threads 1"
  [mpirun_1x1]="--threads 1 --ranks 1"
  [ranks_2x1]="--threads 1 --ranks 2"
  [ranks_1x2]="--threads 2 --ranks 1"
)
read -r -a placements <<<"${PLACEMENTS:-process_1x1 mpirun_1x1 ranks_2x1 ranks_1x2}"
for k in "${placements[@]}"; do
  [[ -n ${runs[$k]+set} ]] || { echo "ranks_vs_threads: no placement '$k' in PLACEMENTS; give some of ${!runs[*]}" >&2; exit 2; }
done
read -r -a pin <<<"${PIN:-}"
printf '%-12s' round; for k in "${placements[@]}"; do printf ' %12s' "$k"; done; echo " (ms a step)"
for r in $(seq "$rounds"); do
  printf '%-12s' "$r"
  for k in "${placements[@]}"; do
    # shellcheck disable=SC2086
    "${pin[@]}" "$root/deploy/launch.sh" "$case_file" --out "$scratch/$k.$r" "${sets[@]}" ${runs[$k]} \
      >"$scratch/$k.$r.txt" 2>&1 || { echo "$k failed: $(tail -3 "$scratch/$k.$r.txt")" >&2; exit 1; }
    printf ' %12s' "$(per_step "$scratch/$k.$r")"
  done
  echo
done
if [[ -d $scratch/ranks_2x1.$rounds ]]; then
  echo "exchanges, last round, 2 ranks:"
  grep -h "^fluid rank" "$scratch/ranks_2x1.$rounds/fluid.log" || true
fi
