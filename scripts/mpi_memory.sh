#!/usr/bin/env bash
# Peak resident memory (VmHWM) of each fluid rank of the flexible case (cases/flexible.textproto)
# at 520 x 960 and 1040 x 1920 on 1, 2 and 4 ranks, for one or more builds side by side
# (docs/performance.md, "Scaling"). Each run: deploy/launch.sh --ranks N --threads 1, a bounded
# held phase and a few coupled steps, a snapshot every few steps (so that rank 0's gather for the
# output is in the peak); each rank's VmHWM is read from /proc every 0.2 s while it runs (VmHWM
# is the kernel's own high-water mark, so a sample misses only what the last 0.2 s added), and
# the ranks of a run on several report their own VmHWM as they end, the stop's checkpoint in it.
#
#   scripts/mpi_memory.sh OUT_DIR [BUILD_DIR ...]          (default: build)
#   e.g. before and after: scripts/mpi_memory.sh /tmp/mem /tmp/main_build build
#   Environment: THINFSI_MEMORY_GRIDS (default "520x960 1040x1920"), THINFSI_MEMORY_RANKS
#   (default "1 2 4"), THINFSI_MEMORY_HELD (held steps, default 12), THINFSI_MEMORY_STEPS
#   (coupled steps, default 4).
# Prints one line per rank: build, grid, ranks, rank, peak MiB, bytes per cell of the grid, and
# bytes per cell of the rank's share (cells / ranks).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
cli_standard "scripts/mpi_memory.sh OUT_DIR [BUILD_DIR ...]" "$@"
for arg in "$@"; do [[ $arg == -* ]] && cli_unknown scripts/mpi_memory.sh "$arg"; done
out=${1:?usage: scripts/mpi_memory.sh OUT_DIR [BUILD_DIR ...]}
shift
builds=("$@")
for b in "${builds[@]}"; do
  [[ -x $b/bin/fluid_service ]] || {
    echo "scripts/mpi_memory.sh: '$b' has no bin/fluid_service; give a build folder" >&2
    exit 2
  }
done
[[ ${#builds[@]} -gt 0 ]] || builds=("$root/build")
grids=${THINFSI_MEMORY_GRIDS:-520x960 1040x1920}
rank_counts=${THINFSI_MEMORY_RANKS:-1 2 4}
held=${THINFSI_MEMORY_HELD:-12}
steps=${THINFSI_MEMORY_STEPS:-4}
mkdir -p "$out"

# sample DIR LAUNCHER_PID: each rank's largest VmHWM into DIR/peaks.txt ("rank kB" lines)
sample() {
  local dir=$1 launcher=$2 pid rank kb
  declare -A peak
  while kill -0 "$launcher" 2>/dev/null; do
    for pid in $(pgrep -f -- "/fluid_service --case" 2>/dev/null); do
      grep -qa -- "$dir/marker" "/proc/$pid/environ" 2>/dev/null || continue
      rank=$(tr '\0' '\n' 2>/dev/null <"/proc/$pid/environ" | sed -n 's/^OMPI_COMM_WORLD_RANK=//p')
      kb=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$pid/status" 2>/dev/null) || continue
      [[ -n $kb ]] || continue
      rank=${rank:-0}
      [[ ${peak[$rank]:-0} -lt $kb ]] && peak[$rank]=$kb
    done
    : >"$dir/peaks.txt.new"
    for rank in $(printf '%s\n' "${!peak[@]}" | sort -n); do
      echo "$rank ${peak[$rank]}" >>"$dir/peaks.txt.new"
    done
    mv "$dir/peaks.txt.new" "$dir/peaks.txt"
    sleep 0.2
  done
}

printf '%-28s %-10s %5s %4s %9s %11s %13s\n' build grid ranks rank peak_MiB B/cell B/cell/rank
for grid in $grids; do
  nx=${grid%x*} ny=${grid#*x}
  for n in $rank_counts; do
    for b in "${builds[@]}"; do
      name=$(basename "$(dirname "$b/x")")_${grid}_$n
      dir=$out/$name
      mkdir -p "$dir"
      THINFSI_BUILD_DIR=$b THINFSI_RUN_MARKER=$dir/marker OMP_WAIT_POLICY=PASSIVE \
        "$root/deploy/launch.sh" "$root/cases/flexible.textproto" --out "$dir/run" --no-plots \
        --quiet --overwrite --ranks "$n" --threads 1 --set grid.nx="$nx" --set grid.ny="$ny" \
        --set hold.max_steps="$held" --set output.interval=0.00001 --max-steps "$steps" \
        >"$dir/launch.txt" 2>&1 &
      launcher=$!
      sample "$dir" "$launcher" &
      sampler=$!
      status=0
      wait "$launcher" || status=$?
      wait "$sampler" 2>/dev/null || true
      [[ $status -eq 0 ]] || echo "mpi_memory: $name exited $status (log $dir/launch.txt)" >&2
      # Each rank of several also reports its own peak as it ends (fluid.log: "peak resident
      # memory X MiB"), after the stop's checkpoint, which a sample can miss: the larger counts.
      sed -n 's/^fluid rank \([0-9]*\) of .*peak resident memory \([0-9.]*\) MiB$/\1 \2/p' \
        "$dir/run/fluid.log" 2>/dev/null |
        awk '{ printf "%d %d\n", $1, $2 * 1024 }' >"$dir/reported.txt"
      awk '$2 > peak[$1] { peak[$1] = $2 } END { for (r in peak) print r, peak[r] }' \
        "$dir/peaks.txt" "$dir/reported.txt" | sort -n >"$dir/peaks.all"
      while read -r rank kb; do
        awk -v b="$b" -v g="$grid" -v n="$n" -v r="$rank" -v kb="$kb" -v c=$((nx * ny)) \
          'BEGIN { printf "%-28s %-10s %5d %4d %9.1f %11.1f %13.1f\n", b, g, n, r, kb / 1024,
                   kb * 1024 / c, kb * 1024 / (c / n) }'
      done <"$dir/peaks.all"
    done
  done
done
