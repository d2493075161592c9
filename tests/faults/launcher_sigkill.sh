#!/usr/bin/env bash
# kill -9 of the launcher: the coordinator sees its parent gone and stops the run as on Ctrl-C
# (a stop checkpoint, summary "interrupted"), the services follow, no process is left, and the
# launcher's temporary folder is already gone (it is removed once the services are up). A
# folder left by a launcher killed while starting is removed by the next launcher.
source "$(dirname "$0")/lib.sh"
out=$work/run
launch_bg "${plate[@]}" --set end_time=400 --set output.interval=0 --set output.checkpoint_interval=0 --out "$out"
wait_for 60 test -s "$out/history.csv" || fail "the run did not start within 60 s"
record
kill -KILL "$launcher"
wait "$launcher" 2>/dev/null
launcher=""  # reaped
none_left 20
[[ $(json "$out/summary.json" ended_by) == interrupted ]] ||
  fail "summary.json: ended_by is '$(json "$out/summary.json" ended_by 2>/dev/null)', not interrupted"
[[ -f $out/checkpoint.json ]] || fail "no stop checkpoint"
expect_in "$out/coordinator.log" "checkpoint checkpoint_"
left=$(ls -d "$TMPDIR"/thinfsi-launch.* 2>/dev/null)
[[ -z $left ]] || fail "the launcher's temporary folder is left: $left"

# A folder of a launcher that is gone (its pid no longer runs), and one of a running process.
sleep 0 & dead=$!; wait $dead
mkdir -p "$TMPDIR/thinfsi-launch.$dead.AAAAAA" "$TMPDIR/thinfsi-launch.$$.BBBBBB"
launch_fg "${plate[@]}" --set end_time=1 --out "$work/next"
[[ $status -eq 0 ]] || fail "the next run: status $status"
[[ ! -e $TMPDIR/thinfsi-launch.$dead.AAAAAA ]] || fail "the next launcher left the dead launcher's folder"
[[ -d $TMPDIR/thinfsi-launch.$$.BBBBBB ]] || fail "the next launcher removed a live process's folder"
pass "kill -9 of the launcher: the run stopped with a checkpoint, no process or folder left"
