#!/usr/bin/env bash
# A coupled step of the fluid on several ranks makes 2 MPI collectives, the broadcasts of its two
# calls, ADVANCE and SET_INTERFACE with its pressure query, and of the fluid's own collectives of
# point-to-point messages 2 gathers (the row sums with dt_CFL, the pressures), no vote ("every
# block physical?") after the stages, no maximum and no agreement (bench/mpi/count_collectives.sh): the cost
# model's "sums" and "other" terms count on it (docs/performance.md,
# "The collectives of a step, counted"), so a collective added to the step must come with the
# model's count.
#   collectives_per_step.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=${1:?usage: collectives_per_step.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: collectives_per_step.sh SOURCE_DIR BUILD_DIR}
out=$(THINFSI_BUILD_DIR=$build bash "$src/bench/mpi/count_collectives.sh" 5)
echo "$out"
count() { awk -v k="$1" '$1 == k { print $2 }' <<<"$out"; }
got="$(count total) $(count gather_rows) $(count gather_items) $(count min_votes) $(count min_max) $(count min_agree)"
[[ $got == "2.00 1.00 1.00 0.00 0.00 0.00" ]] || {
  echo "FAIL: a coupled step makes (MPI collectives, row sums' gathers, items' gathers, votes," \
    "maxima, agreements) $got, not 2 1 1 0 0 0 (update the cost model's count in" \
    "bench/mpi/cost_model.py and fluid_service/parallel/process_grid.cpp, and this test)" >&2
  exit 1
}
echo "PASS: 2 MPI collectives a coupled step, 1 gather of the row sums and 1 of the pressures," \
  "no vote, no maximum and no agreement"
