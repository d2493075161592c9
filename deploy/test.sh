#!/usr/bin/env bash
# Set up, build, and run every test (CTest).
#   deploy/test.sh [ctest arguments...]     e.g. -L fluid, -R Vortex
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "deploy/test.sh [ctest arguments...]" "$@"
bash "$root/deploy/build.sh"
build=${THINFSI_BUILD_DIR:-$root/build}
cd "$build"
# Tests run side by side (ctest -j): idle OpenMP threads must sleep, not spin.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
ctest --output-on-failure -j "$(nproc)" --timeout 900 "$@"
