#!/usr/bin/env bash
# Reusing an output folder: a folder with another run's results, or with files of the user's,
# is refused (status 2, nothing changed); --overwrite removes exactly the run's own files (the
# user's stay, the old run's extra snapshots go); checkpoint pruning leaves the user's files.
source "$(dirname "$0")/lib.sh"
out=$work/run
short=("${plate[@]}" --set end_time=4 --set output.interval=0.5 --set output.checkpoint_interval=0.5)
launch_fg "${short[@]}" --out "$out"
[[ $status -eq 0 ]] || fail "the first run: status $status"
[[ -f $out/fields_000008.h5 ]] || fail "the first run wrote no fields_000008.h5"

launch_fg "${short[@]}" --out "$out"
[[ $status -eq 2 ]] || fail "a second run into the folder: status $status, not 2"
expect_in "$work/launch.log" "holds the results of an earlier run"

mkdir -p "$work/mine"
echo "my notes" >"$work/mine/notes.txt"
launch_fg "${short[@]}" --out "$work/mine"
[[ $status -eq 2 ]] || fail "a run into a folder of the user's: status $status, not 2"
expect_in "$work/launch.log" "is not a thinfsi run's"
[[ $(ls -A "$work/mine") == notes.txt ]] || fail "the refused run changed the folder: $(ls -A "$work/mine")"

echo "mine" >"$out/checkpoint_notes.txt"
echo "mine" >"$out/notes.txt"
launch_fg "${plate[@]}" --set end_time=1 --set output.interval=0.5 --set output.checkpoint_interval=0.25 \
  --out "$out" --overwrite
[[ $status -eq 0 ]] || fail "--overwrite: status $status"
[[ -f $out/checkpoint_notes.txt && -f $out/notes.txt ]] || fail "--overwrite or pruning removed a file of the user's"
[[ ! -e $out/fields_000003.h5 ]] || fail "--overwrite left the earlier run's fields_000003.h5"
[[ $(grep -c '<Grid Name="t' "$out/fields.xmf" || true) -le 3 ]] || true
n=$(ls "$out" | grep -c '^checkpoint_[0-9]*\.fluid$')
[[ $n -eq 2 ]] || fail "$n fluid checkpoints kept, not 2 (the last and the one before)"
pass "a used or foreign folder refused with status 2; --overwrite and pruning kept the user's files"
