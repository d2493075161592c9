#!/usr/bin/env bash
# What the messaging costs (docs/performance.md "Messaging"): the same steps of a coupled
# case in one process (bench/cosim/bench_coupling, the models called directly) and through the
# services (deploy/launch.sh: fluid_service + structure_service + coordinator over loopback TCP).
# Overhead = (services' ms per step - in-process ms per step) / in-process ms per step, for the
# held phase (fluid only) and the coupled phase (fluid + rod).
#
#   scripts/bench_messaging.sh [--case CASE] [--held N] [--coupled M] [--repeats R] [--skip K]
#                              [--threads T] [--no-build] [--keep DIR] [--set key=value]...
#                              [--services-build DIR] [--launch-args "ARGS"]
#
# Defaults: cases/flexible.textproto (260 x 480, the paper's flexible case), 200 held + 200
# coupled steps, 3 repeats (one in-process run and one service run each, alternating), the first
# 10 steps of each phase left out. Per run: the mean ms of the phase's steps; the table gives the
# median and the minimum over the repeats (the machine is shared: take the minimum as the least
# disturbed). It also checks that both ran the same steps (every dt equal to the last bit).
# --services-build DIR: take the services and the coordinator from another build (to compare two
# versions of the messaging against the same baseline). --launch-args: more options for
# deploy/launch.sh, e.g. "--basic-protocol --no-pin" (the messages and the placement of the last
# stop). Environment: THINFSI_BUILD_DIR (default build/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${THINFSI_BUILD_DIR:-$root/build}
source "$root/deploy/cli.sh"
cli_standard "scripts/bench_messaging.sh [options]" "$@"
case_file=$root/cases/flexible.textproto
held=200 coupled=200 repeats=3 skip=10 threads="" do_build=1 keep="" services_build="" launch_args=""
sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --case) case_file=${2:?}; shift 2 ;;
    --held) held=${2:?}; shift 2 ;;
    --coupled) coupled=${2:?}; shift 2 ;;
    --repeats) repeats=${2:?}; shift 2 ;;
    --skip) skip=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    --no-build) do_build=""; shift ;;
    --keep) keep=${2:?}; shift 2 ;;
    --services-build) services_build=${2:?}; shift 2 ;;
    --launch-args) launch_args=${2?}; shift 2 ;;
    --set) sets+=(--set "${2:?}"); shift 2 ;;
    *) cli_unknown bench_messaging "$1" ;;
  esac
done

if [[ -n $do_build ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"$(nproc)" --target bench_coupling coordinator fluid_service \
    structure_service >/dev/null
fi
work=${keep:-$(mktemp -d "${TMPDIR:-/tmp}/thinfsi-bench-messaging.XXXXXX")}
mkdir -p "$work"
[[ -z $keep ]] && trap 'rm -rf "$work"' EXIT
# Both runs take the fluid's OpenMP settings from the environment as it is (deploy/launch.sh sets
# none: libgomp's default wait policy); e.g. OMP_WAIT_POLICY=PASSIVE bash scripts/bench_messaging.sh
# compares both with sleeping OpenMP threads.

# The baseline's OpenMP threads are bound one per CPU as deploy/launch.sh binds the fluid service's
# (unless --launch-args has --no-pin): unbound, one thread wanders between the CPUs and the
# comparison flatters the services (docs/performance.md "Messaging").
baseline_env=(env)
[[ " $launch_args " == *" --no-pin "* ]] ||
  baseline_env=(env "OMP_PROC_BIND=${OMP_PROC_BIND:-close}" "OMP_PLACES=${OMP_PLACES:-threads}")
steps=(--set "hold.max_steps=$held" "${sets[@]}")
for r in $(seq "$repeats"); do
  "${baseline_env[@]}" "$build/bin/bench_coupling" --case "$case_file" "${steps[@]}" --coupled "$coupled" \
    --skip "$skip" ${threads:+--threads "$threads"} --history "$work/inprocess_$r.csv" >/dev/null
  THINFSI_BUILD_DIR=${services_build:-$build} bash "$root/deploy/launch.sh" "$case_file" --quiet --no-plots \
    "${steps[@]}" --max-steps "$coupled" ${threads:+--threads "$threads"} $launch_args \
    --out "$work/services_$r" >"$work/launch_$r.log" 2>&1 ||
    { echo "bench_messaging: the service run failed:" >&2; cat "$work/launch_$r.log" >&2; exit 1; }
done

/usr/bin/python3 - "$work" "$repeats" "$skip" <<'EOF'
import csv, statistics, sys
work, repeats, skip = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])

def phases(path):
    """Per phase: the list of (dt as text, step seconds) in order."""
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            out.setdefault(row["phase"], []).append((row["dt"], float(row["step_seconds"])))
    return out

table = {}
for r in range(1, repeats + 1):
    a = phases(f"{work}/inprocess_{r}.csv")
    b = phases(f"{work}/services_{r}/history.csv")
    for phase in ("held", "coupled"):
        if phase not in a or phase not in b:
            continue
        da = [float(d) for d, _ in a[phase]]
        db = [float(d) for d, _ in b[phase]]
        if da != db:
            sys.exit(f"bench_messaging: repeat {r}, {phase} phase: the two runs took different "
                     f"steps ({len(da)} vs {len(db)} steps, or dt differs)")
        mean = lambda rows: 1e3 * statistics.fmean(s for _, s in rows[skip:])
        table.setdefault(phase, []).append((mean(a[phase]), mean(b[phase])))

print(f"{'phase':8} {'steps':>5} {'in-process ms':>14} {'services ms':>12} {'overhead':>9}"
      f"   (median / min over {repeats} repeats; per repeat: overhead of the means)")
for phase, runs in table.items():
    n = len(phases(f"{work}/inprocess_1.csv")[phase]) - skip
    ip = [x for x, _ in runs]
    sv = [y for _, y in runs]
    ov = [100.0 * (y - x) / x for x, y in runs]
    print(f"{phase:8} {n:5d} {statistics.median(ip):8.3f} / {min(ip):.3f} "
          f"{statistics.median(sv):6.3f} / {min(sv):.3f} "
          f"{statistics.median(ov):5.1f} % / {100.0 * (min(sv) - min(ip)) / min(ip):.1f} %")
    print(f"{'':8} per repeat: " + ", ".join(f"{x:.3f} -> {y:.3f} ms ({o:+.1f} %)"
                                           for (x, y), o in zip(runs, ov)))
EOF
