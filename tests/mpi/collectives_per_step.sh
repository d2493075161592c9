#!/usr/bin/env bash
# A coupled step of the fluid on several ranks makes 3 MPI collectives, the calls' broadcasts
# (bench/mpi/count_collectives.sh): the cost model's "other" term counts on it (docs/performance.md,
# "The collectives of a step, counted"), so a collective added to the step must come with the
# model's count.
#   collectives_per_step.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=${1:?usage: collectives_per_step.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: collectives_per_step.sh SOURCE_DIR BUILD_DIR}
out=$(THINFSI_BUILD_DIR=$build bash "$src/bench/mpi/count_collectives.sh" 5)
echo "$out"
total=$(awk '$1 == "total" { print $2 }' <<<"$out")
[[ $total == 3.00 ]] || {
  echo "FAIL: a coupled step makes $total MPI collectives, not 3 (update the cost model's count" \
    "in bench/mpi/cost_model.py and fluid_service/parallel/process_grid.cpp, and this test)" >&2
  exit 1
}
echo "PASS: 3 MPI collectives a coupled step"
