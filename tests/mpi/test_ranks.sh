#!/usr/bin/env bash
# The fluid service on several MPI ranks against the same case on one process (no mpirun):
# history.csv (but its wall-clock columns), the snapshots and the checkpoints must be the same
# bits (tests/mpi/compare_runs.py). Ranks are oversubscribed, one OpenMP thread each.
#
#   test_ranks.sh BUILD_DIR flexible|oblique|plate|restart|probes|obstacles|order2|rods|errors
#     flexible  cases/flexible_short.textproto on 2, 3 and 4 ranks (process grids 1x2, 1x3, 1x4),
#               the rod released early, so that it moves while it lies across block boundaries;
#               then the rod moved onto the column boundary x = 2.6 of 2x2 and 4x1 (and across
#               the row boundary y = 4.8 of 2x2), on both grids
#     oblique   the flexible case's rod made long and oblique (28 degrees to the vertical, across
#               x = 2.6 and y = 4.8), so that each rank's band window holds only part of it, on
#               1x4 and 2x2
#     plate     cases/plate_18.textproto (the rigid plate) on 2 and 4 ranks (1x2, 2x2) and 4x1
#     restart   2 ranks (2x1) stop at a checkpoint, 3 ranks (1x3) resume; then 1 process resumes
#               from 4 ranks (2x2)
#     probes    cases/shocked_panel.textproto (two pressure probes, in different blocks) on 1x4
#               and 2x2: probes.csv too
#     obstacles cases/shocked_panel_step.textproto (the step, the panel clamped on it) on 4x1 and
#               2x2, whose column boundaries cut through the step, and on 1x5, whose row boundary
#               y = 16 lies one cell above the step's top face, so that the walls of block 1's
#               cells next to the step mirror block 0's cells
#     order2    cases/plate_18.textproto with numerics.ghost_order 2 on 2x2 and 4x1
#     rods      cases/shocked_panel_pair.textproto (two rods on a step, probes and rod probes) on
#               4x1 (a rod in each of two blocks) and 2x2; stopped at a checkpoint on 2x2 and
#               resumed on 1x3
#     implicit  cases/flexible_short.textproto with the implicit coupling scheme (IQN-ILS: the fluid
#               saves its step and repeats it on every rank) on 2x2 and 1x3; stopped at a
#               checkpoint on 2x2 and resumed on 1x3
#     errors    a rank killed mid-run, a non-physical state on rank 1 of 4, bad --process-grid/--ranks,
#               a grid too large for each rank's block, two rods too close in one block of 4x1,
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
usage='usage: test_ranks.sh BUILD_DIR flexible|oblique|plate|restart|probes|obstacles|order2|rods|implicit|errors'
build=${1:?$usage}
what=${2:?$usage}
export THINFSI_BUILD_DIR=$build OMP_WAIT_POLICY=PASSIVE
scratch=$(mktemp -d "${TMPDIR:-/tmp}/thinfsi_mpi_${what}_$$_XXXX")
trap '[[ -n ${KEEP_SCRATCH:-} ]] || rm -rf "$scratch"' EXIT
compare=(/usr/bin/python3 "$root/tests/mpi/compare_runs.py")
fail() { echo "FAIL: $*" >&2; exit 1; }

run() {  # run NAME CASE [launch options...]: a run in $scratch/NAME, its output in NAME.txt
  local name=$1 case_file=$2; shift 2
  "$root/deploy/launch.sh" "$root/$case_file" --out "$scratch/$name" --no-plots --quiet \
    --threads 1 "$@" >"$scratch/$name.txt" 2>&1
}
same() {  # same REFERENCE OTHER MIN_ROWS
  "${compare[@]}" "$scratch/$1" "$scratch/$2" --min-rows "$3" || fail "$2 differs from $1"
}

flexible=(cases/flexible_short.textproto --set hold.max_time=0.0001 --set output.interval=0.0001)
case $what in
  flexible)
    run one "${flexible[@]}" --max-steps 8 || fail "one process: $(tail -3 "$scratch/one.txt")"
    for n in 2 3; do
      run "ranks$n" "${flexible[@]}" --max-steps 8 --ranks "$n" ||
        fail "$n ranks: $(tail -3 "$scratch/ranks$n.txt")"
      same one "ranks$n" 12
    done
    run grid1x4 "${flexible[@]}" --max-steps 8 --ranks 4 --process-grid 1x4 ||
      fail "1x4: $(tail -3 "$scratch/grid1x4.txt")"
    same one grid1x4 12
    middle=("${flexible[@]}" --set structure.geometry.straight.start.x=2.6
      --set structure.geometry.straight.end.x=2.6)
    run middle "${middle[@]}" --max-steps 8 || fail "one process: $(tail -3 "$scratch/middle.txt")"
    for grid in 2x2 4x1; do
      run "grid$grid" "${middle[@]}" --max-steps 8 --ranks 4 --process-grid "$grid" ||
        fail "$grid: $(tail -3 "$scratch/grid$grid.txt")"
      same middle "grid$grid" 12
    done
    ;;
  oblique)
    oblique=("${flexible[@]}" --set structure.geometry.straight.start.x=0.6
      --set structure.geometry.straight.start.y=1.0 --set structure.geometry.straight.end.x=4.6
      --set structure.geometry.straight.end.y=8.6)
    run one "${oblique[@]}" --max-steps 8 || fail "one process: $(tail -3 "$scratch/one.txt")"
    for grid in 1x4 2x2; do
      run "grid$grid" "${oblique[@]}" --max-steps 8 --ranks 4 --process-grid "$grid" ||
        fail "$grid: $(tail -3 "$scratch/grid$grid.txt")"
      same one "grid$grid" 12
    done
    ;;
  plate)
    plate=(cases/plate_18.textproto --set output.interval=0.05)
    run one "${plate[@]}" --max-steps 10 || fail "one process: $(tail -3 "$scratch/one.txt")"
    for n in 2 4; do
      run "ranks$n" "${plate[@]}" --max-steps 10 --ranks "$n" ||
        fail "$n ranks: $(tail -3 "$scratch/ranks$n.txt")"
      same one "ranks$n" 10
    done
    run grid4x1 "${plate[@]}" --max-steps 10 --ranks 4 --process-grid 4x1 ||
      fail "4x1: $(tail -3 "$scratch/grid4x1.txt")"
    same one grid4x1 10
    ;;
  probes | obstacles | order2 | rods)
    case $what in
      probes) args=(cases/shocked_panel.textproto --set output.interval=0.000002) grids=(1x4 2x2) ;;
      obstacles) args=(cases/shocked_panel_step.textproto --set output.interval=0.000002
        --set initial.shock.position=0.1)
        grids=(4x1 2x2 1x5) ;;
      order2) args=(cases/plate_18.textproto --set output.interval=0.05
        --set numerics.ghost_order=2) grids=(2x2 4x1) ;;
      rods) args=(cases/shocked_panel_pair.textproto --set output.interval=0.000005
        --set initial.shock.position=0.035)
        grids=(4x1 2x2) ;;
    esac
    run one "${args[@]}" --max-steps 10 || fail "one process: $(tail -3 "$scratch/one.txt")"
    for grid in "${grids[@]}"; do
      n=$((${grid%x*} * ${grid#*x}))
      run "grid$grid" "${args[@]}" --max-steps 10 --ranks "$n" --process-grid "$grid" ||
        fail "$grid: $(tail -3 "$scratch/grid$grid.txt")"
      same one "grid$grid" 10
    done
    [[ $what == order2 || -s $scratch/one/probes.csv ]] || fail "one process: no probes.csv"
    if [[ $what == rods ]]; then
      # both rods stopped at a checkpoint on 4 ranks (2x2) and resumed on 3 (1x3), against the
      # same on one process (a resumed run's probes.csv starts at the resume)
      for n in 1 4; do
        grid=()
        [[ $n -eq 1 ]] || grid=(--process-grid 2x2)
        run "stop$n" "${args[@]}" --max-steps 5 --ranks "$n" "${grid[@]}" ||
          fail "$n ranks to the checkpoint: $(tail -3 "$scratch/stop$n.txt")"
      done
      run stop1 "${args[@]}" --max-steps 10 --resume ||
        fail "resumed: $(tail -3 "$scratch/stop1.txt")"
      run stop4 "${args[@]}" --max-steps 10 --ranks 3 --process-grid 1x3 --resume ||
        fail "resumed on 1x3: $(tail -3 "$scratch/stop4.txt")"
      same stop1 stop4 10
      differ=$("${compare[@]}" "$scratch/one" "$scratch/stop1" --min-rows 10 2>&1 || true)
      [[ $differ == *"differ: probes.csv: 11 rows against 3"* ]] ||
        fail "resumed on one process against straight: $differ (expected the same history.csv" \
          "and a probes.csv from the resume on)"
    fi
    ;;
  implicit)
    implicit=("${flexible[@]}" --set coupling.scheme=implicit --set coupling.max_iterations=100)
    run one "${implicit[@]}" --max-steps 8 || fail "one process: $(tail -3 "$scratch/one.txt")"
    # every coupled step iterated, so each repeated its fluid step at least once
    /usr/bin/python3 - "$scratch/one/history.csv" <<'EOF2' || fail "one process did not iterate"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["phase"] == "coupled"]
sys.exit(0 if len(rows) == 8 and min(int(r["iterations"]) for r in rows) >= 2 else 1)
EOF2
    for grid in 2x2 1x3; do
      n=$((${grid%x*} * ${grid#*x}))
      run "grid$grid" "${implicit[@]}" --max-steps 8 --ranks "$n" --process-grid "$grid" ||
        fail "$grid: $(tail -3 "$scratch/grid$grid.txt")"
      same one "grid$grid" 12
    done
    run resumed "${implicit[@]}" --max-steps 4 --ranks 4 --process-grid 2x2 ||
      fail "2x2 to the checkpoint: $(tail -3 "$scratch/resumed.txt")"
    run resumed "${implicit[@]}" --max-steps 8 --ranks 3 --process-grid 1x3 --resume ||
      fail "resumed on 1x3: $(tail -3 "$scratch/resumed.txt")"
    same one resumed 12
    ;;
  restart)
    run straight "${flexible[@]}" --max-steps 10 || fail "straight: $(tail -3 "$scratch/straight.txt")"
    run resumed "${flexible[@]}" --max-steps 5 --ranks 2 --process-grid 2x1 || fail "2 ranks: $(tail -3 "$scratch/resumed.txt")"
    run resumed "${flexible[@]}" --max-steps 10 --ranks 3 --resume ||
      fail "resumed on 3 ranks: $(tail -3 "$scratch/resumed.txt")"
    same straight resumed 14
    run back "${flexible[@]}" --max-steps 5 --ranks 4 || fail "4 ranks: $(tail -3 "$scratch/back.txt")"
    run back "${flexible[@]}" --max-steps 10 --resume || fail "resumed on 1: $(tail -3 "$scratch/back.txt")"
    same straight back 14
    ;;
  errors)
    # a bad process grid and too many ranks: exit 2, saying what to use
    set +e
    run grid "${flexible[@]}" --max-steps 2 --ranks 4 --process-grid 3x2
    status=$?
    set -e
    grep -q "3x2 has 6 blocks but the service runs on 4 ranks; give P x Q = 4" \
      "$scratch/grid/fluid.log" ||
      fail "--process-grid 3x2 (status $status): $(cat "$scratch/grid/fluid.log")"
    set +e
    # (10 rows: at most 5 blocks of 2 rows; 6 ranks rather than 60 of the 100-row grid, which
    # could take longer to start on 2 cores than the launcher waits)
    run many cases/plate_18.textproto --set grid.ny=10 --max-steps 2 --ranks 6 --process-grid 1x6
    set -e
    grep -q "use at most 5 ranks along y" "$scratch/many/fluid.log" ||
      fail "--ranks 6 of 10 rows: $(cat "$scratch/many/fluid.log")"
    # rank 0 bound off loopback without keys: refused before anything starts, exit 2
    set +e
    "$root/deploy/launch.sh" "$root/${flexible[0]}" --out "$scratch/nokeys" --no-plots --quiet \
      --ranks 2 --fluid-host 10.213.0.1 >"$scratch/nokeys.txt" 2>&1
    status=$?
    set -e
    [[ $status -eq 2 ]] || fail "--fluid-host without keys: exit $status, not 2"
    grep -q "fluid off loopback, which needs CURVE keys: add --curve-keys DIR" "$scratch/nokeys.txt" ||
      fail "--fluid-host without keys: $(cat "$scratch/nokeys.txt")"
    # a grid too large for the host: each rank counts its own block (and rank 0 the gather of a
    # snapshot), not the whole grid; exit 2 before anything is built
    mpi=(mpirun -np 4 --bind-to none --oversubscribe)
    [[ $(id -u) -eq 0 ]] && mpi+=(--allow-run-as-root)
    set +e
    "${mpi[@]}" "$build/bin/fluid_service" --case "$root/${flexible[0]}" --set grid.nx=1000000 \
      --set grid.ny=1000000 --process-grid 2x2 --threads 1 >"$scratch/memory.txt" 2>&1
    status=$?
    set -e
    [[ $status -eq 2 ]] || fail "a grid too large on 4 ranks: exit $status, not 2"
    for line in "the case needs about 86.5 TB of memory" \
      "fluid rank 0's block: 250 bytes per cell x 500004 x 500004 cells (its 500000 x 500000" \
      "rank 0's gather of the grid while it writes a snapshot: 24 bytes per cell x 1000000 x 1000000"; do
      grep -qF "$line" "$scratch/memory.txt" ||
        fail "a grid too large on 4 ranks: no '$line' in $(cat "$scratch/memory.txt")"
    done
    # two rods too close, their bands meeting in block 0 of 4x1 only (the others' windows hold
    # neither or one): every rank refuses rod 1 with the one process's message, none waits on
    # another (before, rank 0 refused alone and the coordinator timed out)
    sed 's/x: 0.0403/x: 0.0103/g' "$root/cases/shocked_panel_pair.textproto" >"$scratch/close.textproto"
    "$root/deploy/launch.sh" "$scratch/close.textproto" --out "$scratch/close1" --no-plots --quiet \
      --threads 1 --max-steps 2 >"$scratch/close1.txt" 2>&1 && fail "close rods: one process ran"
    expected=$(grep -o "INVALID_ARGUMENT: .*refused SET_INTERFACE: interface: rods 0 and 1 come too close.*" \
      "$scratch/close1.txt" | sed 's/ at tcp:[^ ]* / /') ||
      fail "close rods, one process: $(tail -3 "$scratch/close1.txt")"
    set +e
    timeout 120 "$root/deploy/launch.sh" "$scratch/close.textproto" --out "$scratch/close4" \
      --no-plots --quiet --threads 1 --max-steps 2 --ranks 4 --process-grid 4x1 >"$scratch/close4.txt" 2>&1
    status=$?
    set -e
    [[ $status -eq 3 ]] || fail "close rods on 4x1: exit $status, not 3: $(tail -3 "$scratch/close4.txt")"
    got=$(grep -o "INVALID_ARGUMENT: .*" "$scratch/close4.txt" | sed 's/ at tcp:[^ ]* / /')
    [[ $got == "$expected" ]] || fail "close rods on 4x1: '$got', not '$expected'"
    # A Mach 9 stream started impulsively against the rod, moved down to y = 3.0-3.8 m: the exact
    # Godunov flux leaves a negative pressure behind its lower tip at step 18, in cell (50, 76) on
    # one process, which is in rank 1's rows 60-119 of 4 ranks (the rod in no other rank's), and
    # rank 0 reports it as rank 1's error. (Roe's flux, with its HLLE fallback, runs through.)
    set +e
    run mach9 "${flexible[@]}" --max-steps 20 --ranks 4 --process-grid 1x4 --set numerics.flux=godunov \
      --set boundaries.left.state.u=3000 --set initial.uniform.u=3000 \
      --set structure.geometry.straight.start.y=3.0 --set structure.geometry.straight.end.y=3.8
    status=$?
    set -e
    [[ $status -ne 0 ]] || fail "godunov at Mach 9: the run did not fail"
    grep -Eq "fluid rank 1 of 4: non-physical state in cell \(50, (6[0-9]|[7-9][0-9]|1[01][0-9])\)" \
      "$scratch/mach9.txt" ||
      fail "godunov at Mach 9 (status $status): $(tail -5 "$scratch/mach9.txt")"
    # a rank killed mid-run: the run stops with the launcher naming the rank, no rank left over.
    # The case runs 20 times longer than its own end: history.csv gets its rows in blocks of 64 KB,
    # the first after about 140 of the case's 190 steps, and the kill must come before the end.
    "$root/deploy/launch.sh" "$root/${flexible[0]}" "${flexible[@]:1}" --out "$scratch/kill" \
      --no-plots --quiet --threads 1 --set end_time=0.05 --ranks 3 >"$scratch/kill.txt" 2>&1 &
    launcher=$!
    for _ in $(seq 600); do
      [[ $(wc -l 2>/dev/null <"$scratch/kill/history.csv" || echo 0) -ge 3 ]] && break
      sleep 0.1
    done
    mpirun=$(pgrep -P "$launcher" -x mpirun) || fail "no mpirun under the launcher"
    mapfile -t ranks < <(pgrep -P "$mpirun")
    [[ ${#ranks[@]} -eq 3 ]] || fail "expected 3 ranks under mpirun, found ${#ranks[@]}"
    kill -KILL "${ranks[-1]}"
    set +e
    wait "$launcher"
    status=$?
    set -e
    [[ $status -eq 3 ]] ||
      fail "killed rank: the launcher exited $status, not 3: $(cat "$scratch/kill.txt")"
    grep -q "launch: fluid rank [0-9] with PID .* exited on signal 9 (of 3)" "$scratch/kill.txt" ||
      fail "killed rank: no line naming it: $(cat "$scratch/kill.txt")"
    alive() {  # a process that is neither gone nor a zombie
      local state
      state=$(sed 's/^.*) \(.\).*$/\1/' "/proc/$1/stat" 2>/dev/null) || return 1
      [[ $state != Z ]]
    }
    for p in "${ranks[@]}" "$mpirun"; do
      for _ in $(seq 100); do alive "$p" || break; sleep 0.1; done
      ! alive "$p" || fail "process $p of the fluid service is still running 10 s after the launcher"
    done
    ;;
  *) fail "unknown test '$what' (${usage#*BUILD_DIR })" ;;
esac
echo "PASS: $what"
