#!/usr/bin/env bash
# A full disk (a 200 KiB tmpfs): the run stops at the first write that fails, with an error
# naming the file and the reason (status 4 for the coordinator's history, 3 when a service's
# snapshot fails first); history.csv keeps only complete lines, no partial file is left, no
# process is left. Skipped where the test may not mount a tmpfs.
source "$(dirname "$0")/lib.sh"
out=$work/full
mkdir -p "$out"
mount -t tmpfs -o size=200k tmpfs "$out" 2>"$work/mount.log" ||
  skip "cannot mount a tmpfs here ($(cat "$work/mount.log")); run as root to test a full disk"
mounts+=("$out")
launch_fg "${plate[@]}" --set end_time=400 --set output.interval=0 --out "$out"
[[ $status -eq 4 ]] || fail "status $status, not 4 (a result file could not be written)"
expect_in "$work/launch.log" "history.csv: cannot write the history (No space left on device)"
lines=$(sed -n 's/.*the file keeps its first \([0-9]*\) complete lines.*/\1/p' "$work/launch.log")
[[ -n $lines ]] || fail "the error does not say how many lines were kept"
[[ $(wc -l <"$out/history.csv") -eq $lines ]] || fail "history.csv holds $(wc -l <"$out/history.csv") lines, not $lines"
[[ $(tail -c 1 "$out/history.csv" | od -An -c | tr -d ' ') == '\n' ]] || fail "history.csv ends mid-line"
expect_not_in "$work/launch.log" "Segmentation fault"
bad=$(awk -F, 'NR > 1 && NF != 30' "$out/history.csv" | head -1)
[[ -z $bad ]] || fail "an incomplete line in history.csv: $bad"
partial=$(find "$out" -name '*.partial')
[[ -z $partial ]] || fail "partial files left: $partial"
none_left 5

# A snapshot that does not fit: the fluid service says so, the run stops with status 3.
umount "$out" && mount -t tmpfs -o size=40k tmpfs "$out" || fail "cannot remount the tmpfs"
launch_fg "${plate[@]}" --set end_time=4 --set output.interval=1 --out "$out"
[[ $status -eq 3 ]] || fail "a snapshot on a full disk: status $status, not 3"
expect_in "$work/launch.log" "fields_000000.h5.partial: cannot write (No space left on device"
expect_not_in "$work/launch.log" "Segmentation fault"
partial=$(find "$out" -name '*.partial')
[[ -z $partial ]] || fail "partial files left: $partial"
none_left 5
pass "a full disk: the first failed write stops the run naming the file; history.csv keeps $lines complete lines"
