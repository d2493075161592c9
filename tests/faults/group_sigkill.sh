#!/usr/bin/env bash
# kill -9 of the launcher's whole group (launcher and coordinator at once): the services notice
# that the launcher is gone and, with no request coming, exit within 10 s saying so; the last
# checkpoint stays complete, and --resume continues from it.
source "$(dirname "$0")/lib.sh"
out=$work/run
args=("${plate[@]}" --set end_time=400 --set output.interval=0 --set output.checkpoint_interval=1)
launch_bg "${args[@]}" --out "$out"
wait_for 60 test -f "$out/checkpoint.json" || fail "no checkpoint within 60 s"
record
kill -KILL -- -"$launcher"
wait "$launcher" 2>/dev/null
launcher=""  # reaped
none_left 20
expect_in "$out/fluid.log" "is gone and no request came for 10 s"
expect_in "$out/structure.log" "is gone and no request came for 10 s"
launch_fg "${args[@]}" --set end_time=5 --out "$out" --resume
[[ $status -eq 0 ]] || fail "--resume after the kill: status $status"
pass "kill -9 of the launcher's group: the services exited by themselves, the checkpoint resumed"
