#!/usr/bin/env bash
# The computing programs make idle OpenMP threads sleep unless the environment says otherwise
# (common/openmp_defaults.hpp): libgomp's own report (OMP_DISPLAY_ENV=verbose) of the settings
# the program finally runs with. GOMP_SPINCOUNT '0' is passive waiting; libgomp's default spins
# 300000 times, ACTIVE 30000000000.
#   check_passive_wait.sh PROGRAM...
set -uo pipefail
status=0
last_spin() {  # last_spin VAR=VALUE... : the last GOMP_SPINCOUNT libgomp reports for $program
  env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$@" OMP_DISPLAY_ENV=verbose "$program" --help 2>&1 |
    sed -n "s/^ *GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -n 1
}
check() {  # check WHAT EXPECTED GOT
  if [[ $3 == "$2" ]]; then echo "ok: $program $1: GOMP_SPINCOUNT $3"
  else echo "FAIL: $program $1: GOMP_SPINCOUNT '$3', expected '$2'"; status=1; fi
}
last_places() {  # last_places VAR=VALUE... : the last OMP_PLACES libgomp reports
  env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_PROC_BIND=close OMP_PLACES=threads "$@" \
    OMP_DISPLAY_ENV=verbose "$program" --help 2>&1 | sed -n "s/^ *OMP_PLACES = //p" | tail -n 1
}
for program in "$@"; do
  # Bound threads (as deploy/launch.sh runs the fluid): the new execution keeps every place, not
  # only the one libgomp bound the first execution's thread to.
  places=$(last_places OMP_WAIT_POLICY=PASSIVE)
  if [[ $(last_places) == "$places" ]]; then echo "ok: $program keeps the places $places"
  else echo "FAIL: $program has the places $(last_places), expected $places"; status=1; fi
  check "by default" 0 "$(last_spin)"
  check "with OMP_WAIT_POLICY=ACTIVE" 30000000000 "$(last_spin OMP_WAIT_POLICY=ACTIVE)"
  check "with GOMP_SPINCOUNT=1000" 1000 "$(last_spin GOMP_SPINCOUNT=1000)"
done
exit $status
