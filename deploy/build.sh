#!/usr/bin/env bash
# Installs what is missing, then configures and builds (Release) into build/.
#   deploy/build.sh [extra cmake arguments...]     e.g. -DTHINFSI_SANITIZE=ON
#   Environment: THINFSI_BUILD_DIR (default build/); THINFSI_BUILD_TARGETS, a space-separated
#   list of targets to build instead of all of them (deploy/run.sh builds only what a run needs).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "deploy/build.sh [extra cmake arguments...]" "$@"
bash "$root/deploy/install-deps.sh"
build=${THINFSI_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
read -r -d '' -a targets <<<"${THINFSI_BUILD_TARGETS:-}" || true  # words on any number of lines
cmake --build "$build" -j "$(nproc)" ${targets[@]+--target "${targets[@]}"}
