# Helpers of the fault-injection tests (tests/faults/*.sh): a scratch folder, a launcher run in a
# process group of the test's own, the processes it started, and checks that say what failed.
# Each test kills only processes it started: the launcher's group and the pids it recorded.
set -uo pipefail
root=${THINFSI_ROOT:?THINFSI_ROOT: the repository}
build=${THINFSI_BUILD:?THINFSI_BUILD: the build folder}
bin=$build/bin
name=$(basename "$0" .sh)
work=$(mktemp -d "${TMPDIR:-/tmp}/thinfsi-fault-$name.XXXXXX")
export TMPDIR=$work/tmp  # the launcher's own temporary folders go here, where the test sees them
mkdir -p "$TMPDIR"
launcher=""
# Every process a run of this test started (the launcher and its descendants), as PID:START with
# the start time the kernel gives it: a pid whose process is gone may be reused by another's, and
# only the process with that start time is ours to check or to kill.
started=()

# A small plate (40 x 30 cells) on the rigid structure: about 2600 steps per 20 time units.
plate=("$root/cases/plate_18.textproto" --set grid.nx=40 --set grid.ny=30 --threads 1 --no-plots)

fail() { echo "FAIL: $*" >&2; [[ -f $work/launch.log ]] && sed 's/^/  launch.log: /' "$work/launch.log" >&2; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }
pass() { echo "PASS: $*"; }

# The descendants of a pid, from /proc (nothing is looked up by name).
descendants() {
  local p c
  for p in "$@"; do
    for c in $(cat /proc/"$p"/task/*/children 2>/dev/null); do
      echo "$c"
      descendants "$c"
    done
  done
}
stat_of() {  # stat_of PID: "STATE START" from /proc/PID/stat (fields 3 and 22)
  local line
  line=$(cat /proc/"$1"/stat 2>/dev/null) || return 1
  line=${line##*) }  # the command name, in parentheses, may hold spaces
  read -r -a f <<<"$line"
  echo "${f[0]} ${f[19]}"
}
ours() {  # ours PID:START: that very process still runs (not a zombie, not a reused pid)
  local s
  s=$(stat_of "${1%%:*}") || return 1
  [[ ${s%% *} != Z && ${s#* } == "${1#*:}" ]]
}
remember() {  # remember PID
  local s
  s=$(stat_of "$1") || return 0
  [[ " ${started[*]} " == *" $1:"* ]] || started+=("$1:${s#* }")
}
record() {  # remembers the launcher's current descendants
  local p
  for p in $(descendants "$launcher"); do remember "$p"; done
}
# Starts deploy/launch.sh in the background in a new session and process group, as a shell
# starts a foreground job: the group gets what Ctrl-C sends. (A shell script's background job
# starts with SIGINT ignored, which no bash can undo; Python puts the default action back.)
launch_bg() {
  THINFSI_BUILD_DIR=$build /usr/bin/python3 -c 'import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)
signal.signal(signal.SIGQUIT, signal.SIG_DFL)
os.setsid()
os.execvp("bash", ["bash"] + sys.argv[1:])' "$root/deploy/launch.sh" "$@" >"$work/launch.log" 2>&1 &
  launcher=$!
  remember "$launcher"
}
launch_fg() {  # launch_fg ARGS... : runs to the end; the status in $status
  THINFSI_BUILD_DIR=$build bash "$root/deploy/launch.sh" "$@" >"$work/launch.log" 2>&1
  status=$?
  cat "$work/launch.log" >>"$work/all.log"  # every launch's output, for a look afterwards (KEEP=1)
}
wait_for() {  # wait_for SECONDS COMMAND...: true once the command succeeds
  local deadline=$((SECONDS + $1)); shift
  until "$@"; do
    [[ $SECONDS -ge $deadline ]] && return 1
    [[ -n $launcher ]] && record
    sleep 0.1
  done
}
launcher_status() {  # waits for the background launcher (at most $1 s); its status in $status
  wait_for "$1" bash -c "! kill -0 $launcher 2>/dev/null || [[ \$(awk '{print \$3}' /proc/$launcher/stat) == Z ]]" ||
    fail "the launcher did not exit within $1 s"
  wait "$launcher"
  status=$?
  launcher=""  # reaped: its pid may be another process's from now on
}
none_alive() {
  local e
  for e in "${started[@]}"; do ours "$e" && return 1; done
  return 0
}
none_left() {  # none_left SECONDS: every process the run started is gone within SECONDS
  local e
  launcher="" wait_for "$1" none_alive ||
    fail "processes left $1 s after the end: $(for e in "${started[@]}"; do ours "$e" && tr '\0' ' ' </proc/"${e%%:*}"/cmdline && echo; done)"
}
json() {  # json FILE KEY: a value of summary.json or checkpoint.json, as written
  sed -n "s/^ *\"$2\": \"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}\$/\1/p" "$1" | head -1
}
expect_in() {  # expect_in FILE TEXT
  grep -qF -- "$2" "$1" || fail "$1 does not say '$2'; it holds: $(head -c 2000 "$1")"
}
expect_not_in() {
  ! grep -qF -- "$2" "$1" || fail "$1 says '$2': $(grep -F -- "$2" "$1" | head -3)"
}
cleanup() {
  local e
  [[ -n $launcher ]] && record  # not reaped yet: the pid is still the launcher's
  for e in "${started[@]}"; do
    ours "$e" && kill -CONT "${e%%:*}" 2>/dev/null && kill -KILL "${e%%:*}" 2>/dev/null
  done
  for m in "${mounts[@]}"; do umount "$m" 2>/dev/null; done
  if [[ -n ${KEEP:-} ]]; then echo "kept $work"; else rm -rf "$work"; fi
}
mounts=()
trap cleanup EXIT
