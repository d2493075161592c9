#!/usr/bin/env bash
# Installs what is missing, then configures and builds (Release) into build/.
#   deploy/build.sh [extra cmake arguments...]     e.g. -DTHINFSI_SANITIZE=ON
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "deploy/build.sh [extra cmake arguments...]" "$@"
bash "$root/deploy/install-deps.sh"
build=${THINFSI_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
