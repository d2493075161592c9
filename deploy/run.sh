#!/usr/bin/env bash
# The main job: set up, build, and run the built-in default case (or the case given).
#   deploy/run.sh [CASE.textproto] [fluid_run options...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/deploy/build.sh"
build=${THINFSI_BUILD_DIR:-$root/build}
case_file=${1:-$root/cases/sod_x.textproto}
shift || true
cd "$root"
"$build/bin/fluid_run" "$case_file" "$@"
