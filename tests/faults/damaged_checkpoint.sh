#!/usr/bin/env bash
# A damaged checkpoint is refused on --resume with status 2 and an error naming the file, before
# anything is restored or rewritten: one flipped byte in the .fluid file, a truncated .structure
# file, a missing one, a record with a value that is not a number. Put back, the resume works.
source "$(dirname "$0")/lib.sh"
out=$work/run
args=("${plate[@]}" --set end_time=4 --set output.interval=1 --set output.checkpoint_interval=1)
launch_fg "${args[@]}" --max-steps 200 --out "$out"
[[ $status -eq 0 ]] || fail "the first run: status $status"
prefix=$(json "$out/checkpoint.json" prefix)
fluid=$out/$prefix.fluid structure=$out/$prefix.structure
cp "$fluid" "$work/fluid.good"; cp "$structure" "$work/structure.good"; cp "$out/checkpoint.json" "$work/record.good"
history_before=$(md5sum <"$out/history.csv")

resume_refused() {  # resume_refused WHAT TEXT: --resume fails with status 2 saying TEXT
  launch_fg "${args[@]}" --out "$out" --resume
  [[ $status -eq 2 ]] || fail "$1: status $status, not 2"
  expect_in "$work/launch.log" "$2"
  [[ $(md5sum <"$out/history.csv") == "$history_before" ]] || fail "$1: history.csv was changed"
}
size=$(stat -c %s "$fluid")
printf '\x5a' | dd of="$fluid" bs=1 seek=$((size / 2)) conv=notrunc status=none
cmp -s "$fluid" "$work/fluid.good" || true
resume_refused "a flipped byte" "$prefix.fluid: checksum"
expect_in "$work/launch.log" "the file is damaged"
cp "$work/fluid.good" "$fluid"

head -c 100 "$work/structure.good" >"$structure"
resume_refused "a truncated file" "$prefix.structure: 100 bytes, but"
rm "$structure"
resume_refused "a missing file" "$prefix.structure: missing"
cp "$work/structure.good" "$structure"

sed -i 's/"held_steps": 0/"held_steps": x0/' "$out/checkpoint.json"
resume_refused "a damaged record" "checkpoint.json: not valid JSON"
expect_in "$work/launch.log" "the checkpoint record is damaged (start the run over with --overwrite)"
cp "$work/record.good" "$out/checkpoint.json"

launch_fg "${args[@]}" --out "$out" --resume
[[ $status -eq 0 ]] || fail "the resume from the repaired checkpoint: status $status"
none_left 5
pass "damaged checkpoints refused with status 2 naming the file; the repaired one resumes"
