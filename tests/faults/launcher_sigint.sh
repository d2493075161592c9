#!/usr/bin/env bash
# Ctrl-C in the terminal: SIGINT to the launcher's whole process group. The run stops as SIGINT
# to the coordinator alone does: a stop checkpoint, summary.json "interrupted", status 130, no
# error blaming a service, no process left. --resume then ends the run, and its summary counts
# the outputs of the whole run, as the straight run's does.
source "$(dirname "$0")/lib.sh"
out=$work/run
args=("${plate[@]}" --set end_time=12 --set output.interval=2 --set output.checkpoint_interval=1)
launch_bg "${args[@]}" --out "$out"
wait_for 60 test -f "$out/checkpoint.json" || fail "no checkpoint within 60 s"
record
kill -INT -- -"$launcher"
launcher_status 60
[[ $status -eq 130 ]] || fail "the launcher's status is $status, not 130"
[[ $(json "$out/summary.json" ended_by) == interrupted ]] || fail "summary.json: ended_by is not interrupted"
expect_not_in "$out/coordinator.log" "PEER_GONE"
expect_in "$work/launch.log" "launch: SIGINT: stopping the run at the next step"
expect_in "$out/fluid.log" "shut down by the coordinator"
expect_in "$out/structure.log" "shut down by the coordinator"
expect_in "$work/launch.log" "continue it with --resume"
none_left 5
steps=$(json "$out/checkpoint.json" steps)
[[ $(json "$out/summary.json" steps) == "$steps" ]] || fail "the stop checkpoint is not at the last step"

launch_fg "${args[@]}" --out "$out" --resume
[[ $status -eq 0 ]] || fail "--resume: status $status"
launch_fg "${args[@]}" --out "$work/straight"
[[ $status -eq 0 ]] || fail "the straight run: status $status"
for key in outputs steps time; do
  [[ $(json "$out/summary.json" $key) == $(json "$work/straight/summary.json" $key) ]] ||
    fail "summary.json $key: $(json "$out/summary.json" $key) after the resume, $(json "$work/straight/summary.json" $key) straight"
done
cmp -s "$out/fields.xmf" "$work/straight/fields.xmf" || fail "fields.xmf differs from the straight run's"
pass "Ctrl-C: status 130, stop checkpoint at step $steps, summary interrupted, no process left; the resumed run's summary equals the straight run's"
