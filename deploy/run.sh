#!/usr/bin/env bash
# The main job: set up, build, and run the built-in default case through the services: the rigid
# plate at 18 degrees in a Mach 1.8 stream (cases/plate_18.textproto), printing its lift and
# plateau pressures against the exact values. Any coupled case and launcher option can be given:
#   deploy/run.sh [CASE.textproto] [deploy/launch.sh options...]
# Builds only the programs deploy/launch.sh starts (deploy/test.sh builds the tests and
# benchmarks too, in the same build folder). Python and the plot modules, which only the pictures
# at the end and the Python structure solver need, are installed while the build and the run go
# on; the launcher waits for them before it draws the pictures.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "deploy/run.sh [CASE.textproto] [deploy/launch.sh options...]" "$@"
THINFSI_DEPS="build test" bash "$root/deploy/install-deps.sh"
export THINFSI_DEPS_LOG=${TMPDIR:-/tmp}/thinfsi-install-deps.log
THINFSI_DEPS=python bash "$root/deploy/install-deps.sh" >"$THINFSI_DEPS_LOG" 2>&1 &
export THINFSI_DEPS_PID=$!
THINFSI_DEPS="build test" \
  THINFSI_BUILD_TARGETS=thinfsi_run_programs bash "$root/deploy/build.sh"
case_file=$root/cases/plate_18.textproto  # unless the first argument is a case, not an option
if [[ $# -gt 0 && $1 != -* ]]; then case_file=$1; shift; fi
cd "$root"
# The Python structure solver cannot start before Python is there.
if [[ " $* " == *python* ]] || grep -qE '^\s*solver:\s*"?python' "$case_file" 2>/dev/null; then
  while kill -0 "$THINFSI_DEPS_PID" 2>/dev/null; do sleep 1; done
fi
# The default folder (runs/<case name>) is this script's to reuse: a run again replaces its files
# (--overwrite), unless the run is continued (--resume).
again=--overwrite
for a in "$@"; do [[ $a == --resume || $a == --overwrite ]] && again=""; done
exec bash "$root/deploy/launch.sh" "$case_file" $again "$@"
