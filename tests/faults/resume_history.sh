#!/usr/bin/env bash
# --resume after history.csv was deleted or cut: refused at once (status 2, before any step),
# naming the file and the lines the checkpoint counts; nothing is written.
source "$(dirname "$0")/lib.sh"
out=$work/run
args=("${plate[@]}" --set end_time=4 --set output.interval=1 --set output.checkpoint_interval=1)
launch_fg "${args[@]}" --max-steps 200 --out "$out"
[[ $status -eq 0 ]] || fail "the first run: status $status"
record_before=$(md5sum <"$out/checkpoint.json")
mv "$out/history.csv" "$work/history.csv"
launch_fg "${args[@]}" --out "$out" --resume
[[ $status -eq 2 ]] || fail "a resume without history.csv: status $status, not 2"
expect_in "$work/launch.log" "history.csv is missing, but the checkpoint record says the run had written"
[[ $(md5sum <"$out/checkpoint.json") == "$record_before" ]] || fail "the refused resume changed checkpoint.json"
[[ ! -e $out/history.csv ]] || fail "the refused resume wrote a history.csv"
head -n 20 "$work/history.csv" >"$out/history.csv"
launch_fg "${args[@]}" --out "$out" --resume
[[ $status -eq 2 ]] || fail "a resume with a cut history.csv: status $status, not 2"
expect_in "$work/launch.log" "history.csv holds 20 complete lines"
mv "$work/history.csv" "$out/history.csv"
launch_fg "${args[@]}" --out "$out" --resume
[[ $status -eq 0 ]] || fail "the resume with the history back: status $status"
none_left 5
pass "a resume without its history is refused at once with status 2"
