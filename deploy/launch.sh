#!/usr/bin/env bash
# Runs a coupled case: starts the fluid and structure services on free loopback ports (one
# structure service per structure of a case that lists several), runs the coordinator against
# them, stops everything on exit, returns the coordinator's status.
# Ctrl-C, SIGTERM or SIGHUP stop the run as SIGINT to the coordinator does: a stop checkpoint,
# summary.json saying "interrupted", exit 130; --resume continues it (docs/reliability.md).
#
#   deploy/launch.sh CASE.textproto [options]
#     --structure rod|rigid|python   which structure service (default: the case's structure.solver)
#     --out DIR                      output folder (default: the case's, or runs/<name>)
#     --set key=value                override a case key (repeatable; passed to every process)
#     --fluid-endpoint E             use a fluid service already serving E instead of starting one
#     --structure-endpoint E         the same for the structure (a case with one structure)
#     --threads N                    fluid threads (default: the free CPUs, docs/running.md)
#     --max-steps N                  stop the coupled phase after N steps
#     --resume                       continue from the last checkpoint in the output folder
#     --overwrite                    remove a previous run's files from the output folder first
#                                    (a run refuses a folder holding another run's results)
#     --service-idle-timeout S       a service exits after S seconds without a request from the
#                                    coordinator, saying so (default 300; 0: never)
#     --no-plots                     no pictures or analysis at the end (scripts/plot_run.py, and
#                                    scripts/analyze_flexible.py for a held-then-released rod)
#     --quiet                        no progress lines
#     --basic-protocol               the coordinator uses none of the protocol extensions
#                                    (docs/protocol.md section 5; for comparisons)
#     --no-pin                       let the kernel place every process (see "Placement" below)
#     --curve                        encrypt and authenticate the coupling with CURVE, with keys
#                                    made for this launch and removed at its end (docs/security.md)
#     --curve-keys DIR               the same with the keys of DIR (e.g. shared with a service
#                                    started on another host with --curve-keys)
#     --record                       every message of the run, both ways, into OUT/messages.rec
#                                    (docs/recording.md: thinfsi-recording, thinfsi-replay)
#     --ranks N                      the fluid service on N MPI ranks (mpirun; docs/running.md)
#     --hostfile FILE                with --ranks: the hosts of the ranks (mpirun --hostfile)
#     --process-grid PxQ             with --ranks: the blocks of the grid (default: weighed by the
#                                    structure, docs/running.md "Several processes")
#     --fluid-host ADDRESS           with --ranks: rank 0 binds tcp://ADDRESS:* (its host's address
#                                    that the coordinator reaches; needs --curve or --curve-keys)
#   Environment: THINFSI_BUILD_DIR (default build/), THINFSI_PYTHON (default /usr/bin/python3).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${THINFSI_BUILD_DIR:-$root/build}/bin
python=${THINFSI_PYTHON:-/usr/bin/python3}
source "$root/deploy/cli.sh"
cli_standard "deploy/launch.sh CASE.textproto [options]" "$@"

die() { echo "launch: $*" >&2; exit 2; }
[[ $# -ge 1 ]] || die "usage: deploy/launch.sh CASE.textproto [--structure rod|rigid|python] [--out DIR] [--set key=value]... (--help: every option)"
[[ $1 == -* ]] && cli_unknown launch "$1"
case_file=$1; shift
[[ -r $case_file ]] || die "cannot read the case file '$case_file'"
structure="" out="" fluid_ep="" structure_ep="" threads="" max_steps="" quiet="" resume=""
no_plots="" basic="" record="" pin=1 overwrite="" idle_timeout=300 curve="" curve_keys=""
ranks="" hostfile="" process_grid="" fluid_host=""
sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --structure) structure=${2:?--structure needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    --set) sets+=(--set "${2:?--set needs key=value}"); shift 2 ;;
    --fluid-endpoint) fluid_ep=${2:?}; shift 2 ;;
    --structure-endpoint) structure_ep=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    --max-steps) max_steps=${2:?}; shift 2 ;;
    --quiet) quiet=--quiet; shift ;;
    --resume) resume=--resume; shift ;;
    --overwrite) overwrite=--overwrite; shift ;;
    --service-idle-timeout) idle_timeout=${2:?--service-idle-timeout needs seconds}; shift 2 ;;
    --no-plots) no_plots=1; shift ;;
    --basic-protocol) basic=--basic-protocol; shift ;;
    --record) record=--record; shift ;;
    --no-pin) pin=""; shift ;;
    --curve) curve=1; shift ;;
    --curve-keys) curve_keys=${2:?--curve-keys needs a folder}; curve=1; shift 2 ;;
    --ranks) ranks=${2:?--ranks needs a number}; shift 2 ;;
    --hostfile) hostfile=${2:?--hostfile needs a file}; shift 2 ;;
    --process-grid) process_grid=${2:?--process-grid needs PxQ}; shift 2 ;;
    --fluid-host) fluid_host=${2:?--fluid-host needs an address}; shift 2 ;;
    *) cli_unknown launch "$1" ;;
  esac
done
if [[ -n $ranks ]]; then
  [[ $ranks =~ ^[1-9][0-9]*$ ]] || die "--ranks needs a whole number >= 1; got '$ranks'"
  command -v mpirun >/dev/null || die "--ranks needs mpirun (OpenMPI: bash deploy/install-deps.sh)"
  [[ -z $hostfile || -r $hostfile ]] || die "cannot read the hostfile '$hostfile'"
  [[ -z $fluid_ep ]] || die "--ranks starts the fluid service; it cannot be used with --fluid-endpoint"
elif [[ -n $hostfile || -n $process_grid || -n $fluid_host ]]; then
  die "--hostfile, --process-grid and --fluid-host go with --ranks N"
fi
# Rank 0 off loopback: the coupling must be encrypted (docs/security.md).
[[ -n $fluid_host && -z $curve ]] &&
  die "--fluid-host $fluid_host binds the fluid off loopback, which needs CURVE keys: add --curve-keys DIR (made by thinfsi-keys DIR, readable on rank 0's host) or --curve"
for exe in coordinator fluid_service; do
  [[ -x $bin/$exe ]] || die "$bin/$exe is missing: build first (bash deploy/build.sh)"
done

# With a hostfile the fluid's ranks run on other hosts and check their own memory there; the
# coordinator's check of the case then counts only what this host holds (the rods).
elsewhere=()
[[ -n $hostfile ]] && elsewhere=(--fluid-elsewhere)

# What the case says about its structure (one parser for the case: the coordinator's).
declare -A info
description=$("$bin/coordinator" --case "$case_file" "${sets[@]}" "${elsewhere[@]}" \
  ${out:+--out "$out"} --describe) || exit $?
while IFS='=' read -r key value; do info[$key]=$value; done <<<"$description"
structure_override=$structure
structure=${structure:-${info[solver]}}
out=${info[out]}
# Several structures in one flow: one structure service each, logs structure_<name>.log.
nstructures=${info[structures]:-1}
[[ $nstructures -gt 1 && -n $structure_ep ]] &&
  die "--structure-endpoint serves a case with one structure; this case lists $nstructures"
structure_logs=(structure)
if [[ $nstructures -gt 1 ]]; then
  structure_logs=()
  for ((k = 0; k < nstructures; k++)); do structure_logs+=("structure_${info[name_$k]}"); done
fi
[[ $idle_timeout =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  die "--service-idle-timeout needs seconds >= 0 (0: never); got '$idle_timeout'"
# A long held phase sends the structure services nothing: the coordinator asks each for its
# interface every quarter of their idle deadline so that the deadline only ends a gone run.
keep_alive=$(awk -v t="$idle_timeout" 'BEGIN { print (t > 0 ? t / 4 : 20) }')
# The output folder: empty, or this run's own (a resume, or --overwrite), before any log goes in.
"$bin/coordinator" --case "$case_file" "${sets[@]}" "${elsewhere[@]}" --out "$out" --prepare-out \
  $resume $overwrite ${quiet:+--quiet} || exit $?

# The services write their endpoints into a folder of this launcher's, removed as soon as both
# are read. A launcher killed before that leaves it; the next launcher removes such folders of
# launchers that are gone (the name carries the launcher's pid).
tmp_root=${TMPDIR:-/tmp}
for stale in "$tmp_root"/thinfsi-launch.*.*; do
  [[ -d $stale && -O $stale ]] || continue
  stale_pid=${stale#"$tmp_root"/thinfsi-launch.}
  stale_pid=${stale_pid%%.*}
  [[ $stale_pid =~ ^[0-9]+$ ]] && ! kill -0 "$stale_pid" 2>/dev/null && rm -rf "$stale"
done
run_dir=$(mktemp -d "$tmp_root/thinfsi-launch.$$.XXXXXX")
# CURVE keys (docs/security.md): with --curve alone, made for this launch in a folder of its own
# (mode 0700), removed at exit; every process started here reads them at its start.
keys=() keys_dir=""
if [[ -n $curve ]]; then
  [[ $structure == python ]] && die "--curve: the Python structure solver has no CURVE; use rod or rigid"
  if [[ -z $curve_keys ]]; then
    keys_dir=$(mktemp -d "$tmp_root/thinfsi-launch.$$.keys.XXXXXX")
    curve_keys=$keys_dir
    "$bin/thinfsi-keys" --force --structures "$nstructures" "$curve_keys" >/dev/null ||
      { rm -rf "$keys_dir"; exit 1; }
  fi
  keys=(--curve-keys "$curve_keys")
fi

# Every process started here gets --parent-pid: a service whose launcher is gone exits once no
# request comes for 10 s; the coordinator then stops the run as on Ctrl-C (a stop checkpoint).
# The services run in sessions of their own (setsid), so that a Ctrl-C in the terminal reaches
# only the launcher and the coordinator, which stops them in order.
pids=()
coordinator=""
cleanup() {
  local status=$?
  trap - EXIT INT TERM HUP
  # No early exit here: a process may be gone between two kills (kill then fails), and every
  # process must still be stopped and the run's status returned.
  set +e
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null && kill -CONT "$pid" 2>/dev/null; done
  for _ in $(seq 30); do
    local alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  rm -rf "$run_dir"
  [[ -n $keys_dir ]] && rm -rf "$keys_dir"
  exit "$status"
}
trap cleanup EXIT
# A signal before the coordinator runs ends the launch; once it runs, the coordinator is told
# and the launcher waits for it to stop the run.
on_signal() {
  if [[ -n $coordinator ]] && kill -0 "$coordinator" 2>/dev/null; then
    echo "launch: $1: stopping the run at the next step (a checkpoint, then exit 130)" >&2
    kill -INT "$coordinator" 2>/dev/null || true
  else
    exit 130
  fi
}
trap 'on_signal SIGINT' INT
trap 'on_signal SIGTERM' TERM
trap 'on_signal SIGHUP' HUP

# The logs of a resumed run continue those of the run before.
[[ -z $resume ]] && for name in fluid "${structure_logs[@]}" coordinator; do : >"$out/$name.log"; done
[[ -n $resume ]] && for name in fluid "${structure_logs[@]}" coordinator; do
  echo "--- resumed $(date -u '+%Y-%m-%d %H:%M:%S UTC')" >>"$out/$name.log"
done
start() {  # start NAME COMMAND... : runs it in the background with its log in the output folder
  local name=$1; shift
  "$@" --endpoint-file "$run_dir/$name.endpoint" --parent-pid $$ --idle-timeout "$idle_timeout" \
    >>"$out/$name.log" 2>&1 &
  pids+=($!)
}
wait_endpoint() {  # wait_endpoint NAME PID
  local name=$1 pid=$2
  for _ in $(seq 300); do
    [[ -s $run_dir/$name.endpoint ]] && { cat "$run_dir/$name.endpoint"; return 0; }
    kill -0 "$pid" 2>/dev/null || { echo "launch: the $name service exited at start:" >&2; sed 's/^/  /' "$out/$name.log" >&2; exit 3; }
    sleep 0.1
  done
  echo "launch: the $name service did not start listening within 30 s (log: $out/$name.log)" >&2
  exit 3
}

# Placement (docs/performance.md "Messaging"): the fluid computes on every CPU it is given, one
# OpenMP thread bound to each (the first T when --threads T leaves some free); the coordinator, the
# structure and the fluid's ZeroMQ I/O thread run on one helper CPU, the first free one or else the
# last (where the fluid's last worker waits while its first thread does the serial work and the
# messaging). Unbound, they land on whichever core the kernel picks, often the fluid's first
# thread's, and each message delays it. OMP_PROC_BIND / OMP_PLACES set by the caller are kept.
cpu_list() {  # the CPUs this shell may run on, e.g. "0 1 2 3" from "0-3"
  local spec part
  spec=$(taskset -pc $$ 2>/dev/null) || return 1
  spec=${spec##*: }
  for part in ${spec//,/ }; do
    if [[ $part == *-* ]]; then seq "${part%-*}" "${part#*-}"; else echo "$part"; fi
  done
}
helper=() fluid_env=() io_cpu=()
if [[ -n $pin ]] && command -v taskset >/dev/null && mapfile -t cpus < <(cpu_list) &&
   [[ ${#cpus[@]} -ge 2 ]]; then
  spare=${cpus[-1]}
  [[ -n $threads && $threads =~ ^[0-9]+$ && $threads -ge 1 && $threads -lt ${#cpus[@]} ]] &&
    spare=${cpus[$threads]}
  helper=(taskset -c "$spare")
  fluid_env=(env "OMP_PROC_BIND=${OMP_PROC_BIND:-close}" "OMP_PLACES=${OMP_PLACES:-threads}")
  io_cpu=(--io-cpu "$spare")
fi

if [[ -n $ranks ]]; then
  # One OpenMP thread per rank unless --threads says otherwise; mpirun binds nothing (the ranks
  # and their threads share the CPUs as the kernel places them). The service's parent is mpirun:
  # the inner shell gives mpirun's pid (its own, kept by exec) as --parent-pid, on rank 0's host.
  mpi=(mpirun -np "$ranks" --bind-to none)
  if [[ -n $hostfile ]]; then mpi+=(--hostfile "$hostfile"); else mpi+=(--oversubscribe); fi
  [[ $(id -u) -eq 0 ]] && mpi+=(--allow-run-as-root)
  parent='--parent-pid $$'
  [[ -n $hostfile ]] && parent=''  # rank 0 may run on another host
  # --fluid-host: rank 0 binds a free port of that address, for a coordinator on another host.
  bind=()
  [[ -n $fluid_host ]] && bind=(--endpoint "tcp://$fluid_host:*" --allow-remote)
  setsid bash -c "exec \"\$@\" $parent" mpirun "${mpi[@]}" "$bin/fluid_service" --case "$case_file" \
    "${sets[@]}" --threads "${threads:-1}" ${process_grid:+--process-grid "$process_grid"} \
    "${bind[@]}" "${keys[@]}" \
    --endpoint-file "$run_dir/fluid.endpoint" --idle-timeout "$idle_timeout" \
    >>"$out/fluid.log" 2>&1 &
  pids+=($!)
  fluid_ep=$(wait_endpoint fluid "${pids[-1]}")
  [[ -z $quiet ]] && echo "launch: fluid service on $ranks ranks (mpirun pid ${pids[-1]}) serving $fluid_ep, log $out/fluid.log"
elif [[ -z $fluid_ep ]]; then
  start fluid "${fluid_env[@]}" setsid "$bin/fluid_service" --case "$case_file" "${sets[@]}" \
    ${threads:+--threads "$threads"} "${io_cpu[@]}" --run-dir "$out" "${keys[@]}"
  fluid_ep=$(wait_endpoint fluid "${pids[-1]}")
  [[ -z $quiet ]] && echo "launch: fluid service (pid ${pids[-1]}) serving $fluid_ep, log $out/fluid.log"
fi
structure_eps=()
if [[ -n $structure_ep ]]; then
  structure_eps=("$structure_ep")
else
  for ((k = 0; k < nstructures; k++)); do
    suffix=""; [[ $k -gt 0 ]] && suffix=_$k
    solver=${structure_override:-${info[solver$suffix]}}
    log=${structure_logs[$k]}
    read -r -a geometry <<<"${info[structure_args$suffix]}"
    case $solver in
      rod) [[ -x $bin/structure_service ]] || die "$bin/structure_service is missing"
           index=(); [[ $nstructures -gt 1 ]] && index=(--structure-index "$k")
           start "$log" "${helper[@]}" setsid "$bin/structure_service" --case "$case_file" "${sets[@]}" \
             "${index[@]}" --run-dir "$out" "${keys[@]}" ;;
      rigid) key_name=(); [[ -n $curve ]] && key_name=(--curve-name "structure-$k")
             start "$log" "${helper[@]}" setsid "$bin/rigid_structure_service" "${geometry[@]}" \
               --name rigid-plate --run-dir "$out" "${keys[@]}" "${key_name[@]}" ;;
      python) mass=()
              [[ ${info[mass_per_length$suffix]} != 0 ]] && mass=(--mass-per-length "${info[mass_per_length$suffix]}")
              start "$log" "${helper[@]}" setsid "$python" "$root/python/structure_solver.py" "${geometry[@]}" \
                "${mass[@]}" --proto-dir "${bin%/bin}/python" --run-dir "$out" ;;
      *) die "unknown structure solver '$solver' (rod, rigid or python)" ;;
    esac
    ep=$(wait_endpoint "$log" "${pids[-1]}")
    structure_eps+=("$ep")
    [[ -z $quiet ]] && echo "launch: $solver structure service (pid ${pids[-1]}) serving ${structure_eps[-1]}, log $out/$log.log"
  done
fi
structure_args=()
for ep in "${structure_eps[@]}"; do structure_args+=(--structure "$ep"); done

# Progress: every coordinator line goes to coordinator.log; in a terminal the step lines share one
# updating line, elsewhere (CI, a pipe) they are printed as they come.
show_progress() {
  local line tty=0 pending=0
  [[ -t 1 ]] && tty=1
  while IFS= read -r line; do
    printf '%s\n' "$line" >>"$out/coordinator.log"
    if [[ $tty -eq 1 && $line == *" step "*"steps/s"* ]]; then
      printf '\r%s\033[K' "$line"; pending=1
    else
      [[ $pending -eq 1 ]] && printf '\n'; pending=0
      printf '%s\n' "$line"
    fi
  done
  [[ $pending -eq 1 ]] && printf '\n'
  return 0
}
rm -rf "$run_dir"  # the endpoints are read

set +e
"${helper[@]}" "$bin/coordinator" --case "$case_file" "${sets[@]}" "${elsewhere[@]}" --out "$out" --fluid "$fluid_ep" \
  "${structure_args[@]}" ${max_steps:+--max-steps "$max_steps"} $quiet $resume $basic $record \
  "${keys[@]}" --keep-alive "$keep_alive" --parent-pid $$ > >(show_progress) 2>&1 &
coordinator=$!
pids+=("$coordinator")
# `wait` returns early when a trapped signal arrives; the coordinator is then stopping the run.
while :; do
  wait "$coordinator"
  status=$?
  [[ $status -gt 128 ]] && kill -0 "$coordinator" 2>/dev/null && continue
  break
done
if [[ $status -gt 128 ]]; then  # an interrupted wait or the coordinator's own status: ask again
  wait "$coordinator" 2>/dev/null
  again=$?
  [[ $again -ne 127 ]] && status=$again
fi
set -e
sleep 0.1  # let the progress filter print the last lines
[[ $status -eq 130 ]] &&
  echo "launch: the run was interrupted and stopped at a checkpoint; continue it with --resume" >&2
# A rank of the fluid that died takes the whole MPI job with it; mpirun's log names the rank.
if [[ $status -ne 0 && -n $ranks ]]; then
  for _ in $(seq 50); do kill -0 "${pids[0]}" 2>/dev/null || break; sleep 0.1; done
  dead=$(grep -o -m1 "process rank [0-9]* with PID [0-9]* on node [^ ]* exited on signal [0-9]*" \
    "$out/fluid.log" 2>/dev/null) || true
  [[ -n $dead ]] && echo "launch: fluid rank ${dead#process rank } (of $ranks): the fluid service stopped" \
    "(mpirun, $out/fluid.log)" >&2
fi

# Pictures of the run (docs/plots.md), unless asked not to or the run failed.
if [[ $status -eq 0 && -z $no_plots ]]; then
  # deploy/run.sh installs the Python packages while it builds: wait for them (THINFSI_DEPS_PID).
  if [[ -n ${THINFSI_DEPS_PID:-} ]] && kill -0 "$THINFSI_DEPS_PID" 2>/dev/null; then
    [[ -z $quiet ]] && echo "launch: waiting for the Python packages the pictures need (installing, log ${THINFSI_DEPS_LOG:-})"
    while kill -0 "$THINFSI_DEPS_PID" 2>/dev/null; do sleep 1; done
  fi
  if ! /usr/bin/python3 -c 'import h5py, matplotlib' 2>/dev/null; then
    echo "launch: no pictures: python3-h5py and python3-matplotlib are missing (bash deploy/install-deps.sh${THINFSI_DEPS_LOG:+; log $THINFSI_DEPS_LOG})" >&2
  else
    /usr/bin/python3 "$root/scripts/plot_run.py" "$out" >"$out/plots.log" 2>&1 \
      && echo "launch: pictures in $out/plots" \
      || echo "launch: the plots failed (see $out/plots.log); the results are complete" >&2
    # A held-then-released rod (the paper's flexible case): its figures into summary.json, the
    # frames at the paper's times and the animation into plots/ (docs/validation.md).
    if [[ ${info[analysis]:-} == flexible && $structure == rod && -z $max_steps ]]; then
      /usr/bin/python3 "$root/scripts/analyze_flexible.py" "$out" --summary >"$out/analysis.log" 2>&1 \
        && { [[ -n $quiet ]] || grep -E '^ *[0-9]\. |^   ' "$out/analysis.log"
             echo "launch: the flexible case's figures in $out/summary.json (\"flexible\"), report $out/flexible_report.json"; } \
        || echo "launch: the analysis failed (see $out/analysis.log); the results are complete" >&2
    fi
  fi
fi
exit "$status"
