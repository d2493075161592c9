#!/usr/bin/env bash
# Where the time of the paper's flexible case goes (docs/performance.md, "The flexible case end to
# end"): runs cases/flexible.textproto through the launcher with the fluid service under
# `perf record`, then splits the fluid service's CPU samples into the fluid solver (fluxes,
# reconstruction, RK2), the ghost fluid band, messaging (ZeroMQ, protobuf), output (HDF5) and the
# rest, and prints them with the run's own timings from summary.json (the coordinator's step,
# output and history times, each service's time in its handlers).
#
# Usage: scripts/profile_flexible.sh [OUT_DIR] [--set key=value ...]   (default /tmp/thinfsi_profile)
#   env: THINFSI_BUILD_DIR (build/). Needs perf (linux-perf) and permission to use it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${THINFSI_BUILD_DIR:-$root/build}/bin
source "$root/deploy/cli.sh"
cli_standard "scripts/profile_flexible.sh [OUT_DIR] [--set key=value ...]" "$@"
out=/tmp/thinfsi_profile
if [[ $# -gt 0 && $1 != -* ]]; then out=$1; shift; fi
for ((k = 1; k <= $#; k += 2)); do  # only --set key=value pairs pass on to the services
  [[ ${!k} == --set && $k -lt $# ]] || cli_unknown profile_flexible "${!k}"
done
command -v perf >/dev/null || { echo "profile_flexible: perf is missing (apt-get install linux-perf)" >&2; exit 2; }
case_file=$root/cases/flexible.textproto
rm -rf "$out"
mkdir -p "$out"
endpoint=$out/fluid.endpoint
perf record -F 499 -o "$out/perf.data" -- "$bin/fluid_service" --case "$case_file" "$@" \
  --endpoint-file "$endpoint" >"$out/fluid_perf.log" 2>&1 &
perf_pid=$!
trap 'kill "$perf_pid" 2>/dev/null || true' EXIT
for _ in $(seq 300); do [[ -s $endpoint ]] && break; sleep 0.1; done
[[ -s $endpoint ]] || { echo "profile_flexible: the fluid service did not start (see $out/fluid_perf.log)" >&2; exit 3; }
THINFSI_BUILD_DIR=${bin%/bin} bash "$root/deploy/launch.sh" "$case_file" "$@" --quiet --no-plots --overwrite \
  --fluid-endpoint "$(cat "$endpoint")" --out "$out/run"
wait "$perf_pid" || true
trap - EXIT
perf report -i "$out/perf.data" --stdio --no-children --sort dso,sym --percent-limit 0 2>/dev/null \
  >"$out/perf_report.txt"

/usr/bin/python3 - "$out" <<'EOF'
import json, re, sys
out = sys.argv[1]
groups = {"fluid solver": 0.0, "ghost band": 0.0, "OpenMP waits": 0.0, "kernel": 0.0,
          "messaging": 0.0, "output": 0.0, "other": 0.0}
for line in open(f"{out}/perf_report.txt"):
    m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+\[([.k])\]\s+(.*)", line)
    if not m:
        continue
    share, dso, kind, sym = float(m.group(1)), m.group(2), m.group(3), m.group(4)
    if kind == "k" or "kernel" in dso:
        groups["kernel"] += share
    elif "libgomp" in dso:
        groups["OpenMP waits"] += share
    elif re.search(r"zmq|protobuf", dso) or re.search(r"zmq|google::|thinfsi::cosim", sym):
        groups["messaging"] += share
    elif "hdf5" in dso or re.search(r"H5|Snapshot|write_checkpoint", sym):
        groups["output"] += share
    elif "ghost::" in sym:
        groups["ghost band"] += share
    elif "fluid::" in sym:
        groups["fluid solver"] += share
    else:
        groups["other"] += share
s = json.load(open(f"{out}/run/summary.json"))
print(f"run: {s['held_steps']} held + {s['steps']} coupled steps, wall {s['wall_seconds']:.1f} s; "
      f"coordinator: steps {s['step_seconds']:.1f} s (messaging {100 * s['messaging_fraction']:.1f} % "
      f"of it), output {s['output_seconds']:.2f} s ({s['outputs']} outputs), history "
      f"{s['history_seconds']:.2f} s; inside the services: fluid {s.get('fluid_service_seconds', 0):.1f} s, "
      f"structure {s.get('structure_service_seconds', 0):.2f} s")
print("fluid service CPU samples (perf, all threads):")
for k, v in groups.items():
    print(f"  {k:13s} {v:5.1f} %")
EOF
