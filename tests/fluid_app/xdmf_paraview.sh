#!/usr/bin/env bash
# Runs a tiny coupled case (the flexible rod on a 65 x 120 grid, 0.5 ms held and 0.5 ms released,
# three snapshots) through deploy/launch.sh, then opens its fields.xmf with ParaView's XDMF readers
# (scripts/check_xdmf.py). Exits 77 (skipped) when ParaView's Python modules are missing.
#   xdmf_paraview.sh SOURCE_DIR BUILD_DIR OUT_DIR
set -euo pipefail
root=$1 build=$2 out=$3
python=${THINFSI_PYTHON:-/usr/bin/python3}
if ! "$python" -c "import paraview.simple" >/dev/null 2>&1; then
  echo "xdmf_paraview: SKIP: no ParaView Python modules for $python (Debian: python3-paraview)"
  exit 77
fi
rm -rf "$out"
THINFSI_BUILD_DIR=$build bash "$root/deploy/launch.sh" "$root/cases/flexible_short.textproto" \
  --quiet --no-plots --threads 1 --out "$out" \
  --set grid.nx=65 --set grid.ny=120 --set hold.max_time=0.0005 --set end_time=0.0005 \
  --set output.interval=0.00025
exec "$python" "$root/scripts/check_xdmf.py" "$out"
