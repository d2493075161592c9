#!/usr/bin/env bash
# The main job: set up, build, and run the built-in default case through the services: the rigid
# plate at 18 degrees in a Mach 1.8 stream (cases/plate_18.textproto), printing its lift and
# plateau pressures against the exact values. Any coupled case and launcher option can be given:
#   deploy/run.sh [CASE.textproto] [deploy/launch.sh options...]
# Builds only the programs deploy/launch.sh starts (deploy/test.sh builds the tests and
# benchmarks too, in the same build folder).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "deploy/run.sh [CASE.textproto] [deploy/launch.sh options...]" "$@"
THINFSI_BUILD_TARGETS="coordinator fluid_service structure_service rigid_structure_service
  thinfsi_coupling_python" bash "$root/deploy/build.sh"
case_file=$root/cases/plate_18.textproto  # unless the first argument is a case, not an option
if [[ $# -gt 0 && $1 != -* ]]; then case_file=$1; shift; fi
cd "$root"
exec bash "$root/deploy/launch.sh" "$case_file" "$@"
