#!/usr/bin/env bash
# A hung service (SIGSTOP: alive, not answering): the coordinator notices it within seconds (the
# connection's heartbeat), names it, and stops with status 3; the last checkpoint stays intact
# and --resume continues the run from it.
source "$(dirname "$0")/lib.sh"
out=$work/run
args=("${plate[@]}" --set end_time=400 --set output.interval=0 --set output.checkpoint_interval=1)
launch_bg "${args[@]}" --out "$out"
wait_for 60 test -f "$out/checkpoint.json" || fail "no checkpoint within 60 s"
record
fluid=$(sed -n 's/^launch: fluid service (pid \([0-9]*\)).*/\1/p' "$work/launch.log")
[[ -n $fluid ]] || fail "the launcher did not say the fluid service's pid"
kill -STOP "$fluid"
launcher_status 60
[[ $status -eq 3 ]] || fail "the launcher's status is $status, not 3"
expect_in "$out/coordinator.log" "thinfsi-fluid"
none_left 10
prefix=$(json "$out/checkpoint.json" prefix)
[[ -f $out/$prefix.fluid && -f $out/$prefix.structure ]] || fail "the last checkpoint $prefix is not complete"
launcher=""
launch_fg "${args[@]}" --set end_time=5 --out "$out" --resume
[[ $status -eq 0 ]] || fail "--resume after the hang: status $status"
pass "a hung fluid service: named, status 3, no process left, the last checkpoint resumed"
