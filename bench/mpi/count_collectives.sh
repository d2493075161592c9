#!/usr/bin/env bash
# The collectives a coupled step of the fluid on several ranks makes, counted on a run: the
# case (default cases/flexible_short.textproto) on 2 ranks for STEPS and for 2 STEPS coupled
# steps, each rank's MPI collectives counted by an LD_PRELOAD library over the MPI profiling
# interface (bench/mpi/count_collectives.c, built here with mpicc); the difference over STEPS is
# what a step makes, beside the set-up and the end (the gathers of fluid_parallel::tree_gather and the
# minima and allgather of fluid_service/parallel/collectives.hpp are point-to-point messages, not
# counted here). The cost model's "other" and "sums" terms
# (bench/mpi/cost_model.py, fluid_service/parallel/process_grid.cpp) take their count from it.
#
#   bench/mpi/count_collectives.sh [STEPS [CASE]]      (default 20 steps)
#   Environment: THINFSI_BUILD_DIR (default build/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
steps=${1:-20}
case_file=${2:-$root/cases/flexible_short.textproto}
[[ $steps =~ ^[1-9][0-9]*$ ]] || { echo "count_collectives: STEPS must be a positive integer, not '$steps'" >&2; exit 2; }
command -v mpicc >/dev/null || { echo "count_collectives: no mpicc (bash deploy/install-deps.sh)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/thinfsi_collectives_XXXX")
trap 'rm -rf "$work"' EXIT
mpicc -shared -fPIC -O2 -o "$work/libcount.so" "$root/bench/mpi/count_collectives.c"
counts() {  # rank 1's counts after N coupled steps: "kind count ..." on one line
  LD_PRELOAD=$work/libcount.so "$root/deploy/launch.sh" "$case_file" --ranks 2 --max-steps "$1" \
    --out "$work/run_$1" --no-plots --quiet --overwrite >"$work/launch_$1.log" 2>&1 ||
    { echo "count_collectives: the run of $1 steps failed (its log: ${work}/launch_$1.log)" >&2; cat "$work/launch_$1.log" >&2; exit 1; }
  grep -h "^COLLECTIVES rank 1:" "$work/run_$1"/*.log | head -1 | sed 's/^COLLECTIVES rank 1: //'
}
short=$(counts "$steps")
long=$(counts $((2 * steps)))
[[ -n $short && -n $long ]] || { echo "count_collectives: no counts in the fluid's log" >&2; exit 1; }
echo "collectives a coupled step on 2 ranks ($(basename "$case_file"), rank 1, over $steps steps):"
paste <(tr ' ' '\n' <<<"$short" | paste - -) <(tr ' ' '\n' <<<"$long" | paste - -) |
  awk -v n="$steps" '{ printf "  %-18s %6.2f\n", $1, ($4 - $2) / n }'
