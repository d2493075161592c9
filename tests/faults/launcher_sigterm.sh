#!/usr/bin/env bash
# SIGTERM to the launcher alone (what a batch system sends): the same clean stop as Ctrl-C, here
# with the rod structure service.
source "$(dirname "$0")/lib.sh"
out=$work/run
launch_bg "$root/cases/flexible_short.textproto" --threads 1 --no-plots --set grid.nx=40 \
  --set grid.ny=60 --set hold.max_steps=20 --set hold.max_time=0 --set end_time=1 \
  --set output.checkpoint_interval=0 --out "$out"
wait_for 60 grep -q "coupled step" "$out/coordinator.log" || wait_for 60 test -s "$out/history.csv" ||
  fail "the run did not start within 60 s"
sleep 1
record
kill -TERM "$launcher"
launcher_status 60
[[ $status -eq 130 ]] || fail "the launcher's status is $status, not 130"
[[ $(json "$out/summary.json" ended_by) == interrupted ]] || fail "summary.json: ended_by is not interrupted"
[[ -f $out/checkpoint.json ]] || fail "no stop checkpoint (checkpoint_interval 0: the only one)"
expect_in "$out/structure.log" "shut down by the coordinator"
expect_not_in "$out/coordinator.log" "PEER_GONE"
none_left 5
pass "SIGTERM to the launcher: status 130, a stop checkpoint with checkpoint_interval 0, no process left"
