#!/usr/bin/env bash
# kill -9 of a service: the coordinator reports PEER_GONE naming it at once, the launcher ends
# with status 3, no process is left.
source "$(dirname "$0")/lib.sh"
out=$work/run
launch_bg "${plate[@]}" --set end_time=400 --set output.interval=0 --out "$out"
wait_for 60 test -s "$out/history.csv" || fail "the run did not start within 60 s"
record
structure=$(sed -n 's/^launch: rigid structure service (pid \([0-9]*\)).*/\1/p' "$work/launch.log")
[[ -n $structure ]] || fail "the launcher did not say the structure service's pid"
kill -KILL "$structure"
launcher_status 10
[[ $status -eq 3 ]] || fail "the launcher's status is $status, not 3"
expect_in "$out/coordinator.log" "PEER_GONE"
expect_in "$out/coordinator.log" "rigid"
none_left 5
pass "kill -9 of the structure service: PEER_GONE naming it, status 3, no process left"
