#!/usr/bin/env bash
# A recording after its coordinator was killed (SIGKILL: nothing of it runs after) holds every
# step up to the last whole one (docs/recording.md): the records are written once a step, so
# the file ends at a step's end, readable, with as many fluid as structure ADVANCED replies.
# Unless the kill lands inside that one write: Linux stops a killed process's write() between
# pages, so the file then ends at a page boundary, inside the step being written, and the whole
# messages before the cut are read (it happened once in CI: 229376 bytes, 56 pages, whole
# messages to byte 222905). A file cut inside a message is read up to it, and the viewer says
# where it stops.
#   recording_cut.sh   (THINFSI_ROOT, THINFSI_BUILD: repository, build)
set -uo pipefail
source "$(dirname "$0")/lib.sh" recording-cut

case_file=$root/cases/flexible_short.textproto
sets=(--set grid.nx=65 --set grid.ny=120 --set hold.enabled=false)
out=$work/run
"$bin/coordinator" --case "$case_file" "${sets[@]}" --out "$out" --prepare-out --quiet ||
  fail "the run folder could not be prepared"
"$bin/fluid_service" --case "$case_file" "${sets[@]}" --threads 1 --run-dir "$out" \
  --endpoint-file "$work/fluid.ep" --idle-timeout 60 >"$work/fluid.log" 2>&1 &
pids+=($!)
"$bin/structure_service" --case "$case_file" "${sets[@]}" --run-dir "$out" \
  --endpoint-file "$work/structure.ep" --idle-timeout 60 >"$work/structure.log" 2>&1 &
pids+=($!)
for _ in $(seq 600); do [[ -s $work/fluid.ep && -s $work/structure.ep ]] && break; sleep 0.1; done
[[ -s $work/fluid.ep && -s $work/structure.ep ]] || fail "the services did not start"
"$bin/coordinator" --case "$case_file" "${sets[@]}" --out "$out" --fluid "$(cat "$work/fluid.ep")" \
  --structure "$(cat "$work/structure.ep")" --quiet --record >"$work/coordinator.log" 2>&1 &
coordinator=$!
pids+=($coordinator)
rec=$out/messages.rec
advanced() {  # advanced LISTING PEER: the ADVANCED replies from PEER in a listing
  grep -c "<- $2 .* ADVANCED seq" "$1"
}
# The recording is read while the run writes it, until it holds 3 whole steps.
seen=0
for _ in $(seq 1200); do
  if [[ -s $rec ]] && "$bin/thinfsi-recording" "$rec" >"$work/live.txt" 2>"$work/live.err"; then
    seen=$(advanced "$work/live.txt" fluid)
    [[ $seen -ge 3 ]] && break
  fi
  kill -0 "$coordinator" 2>/dev/null || { cat "$work/coordinator.log" >&2; fail "the run ended"; }
  sleep 0.1
done
[[ $seen -ge 3 ]] || fail "the recording did not reach 3 steps: $(tail -3 "$work/live.txt")"
kill -KILL "$coordinator"
wait "$coordinator" 2>/dev/null
"$bin/thinfsi-recording" "$rec" >"$work/list.txt" || fail "thinfsi-recording cannot read $rec"
fluid=$(advanced "$work/list.txt" fluid) structure=$(advanced "$work/list.txt" structure)
[[ $fluid -ge $seen ]] || fail "$fluid fluid ADVANCED after the kill, $seen seen before it"
size=$(stat -c %s "$rec") page=$(getconf PAGESIZE)
if ((size % page != 0)); then  # the last write was whole: the file ends at a step's end
  grep -q "cut short" "$work/list.txt" &&
    fail "the file ends inside a message: $(tail -2 "$work/list.txt")"
  [[ $fluid -eq $structure ]] ||
    fail "the file does not end at a step's end: $fluid fluid and $structure structure ADVANCED"
  echo "killed after $fluid whole steps: the recording ends at the step's end"
else  # the kill may have cut the last write at this page boundary: the steps before it are whole
  ((fluid - structure <= 1 && structure - fluid <= 1)) ||
    fail "a step before the last is not whole: $fluid fluid and $structure structure ADVANCED"
  echo "killed inside the write of a step ($size bytes, $((size / page)) pages):" \
    "$structure whole steps and the whole messages of the next are read"
fi

# A file cut inside its last message: the whole ones are read, and the viewer says where.
# (A file already cut by the kill is first cut back to its whole messages.)
whole=$(sed -n 's/.*whole messages end at byte \([0-9]*\) of.*/\1/p' "$work/list.txt")
head -c "${whole:-$size}" "$rec" >"$work/whole.rec"
"$bin/thinfsi-recording" "$work/whole.rec" >"$work/list.txt" || fail "$work/whole.rec is not read"
head -c $((${whole:-$size} - 3)) "$rec" >"$work/cut.rec"
"$bin/thinfsi-recording" "$work/cut.rec" >"$work/cut.txt" || fail "the cut file is not read"
[[ $(grep -c '^#' "$work/cut.txt") -eq $(($(grep -c '^#' "$work/list.txt") - 1)) ]] ||
  fail "the cut file does not list every message but the last"
grep -q "cut short inside a message: the file's whole messages end at byte " "$work/cut.txt" ||
  fail "the viewer does not say where the cut file stops: $(tail -1 "$work/cut.txt")"
tail -1 "$work/cut.txt"
