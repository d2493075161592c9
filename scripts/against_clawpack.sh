#!/usr/bin/env bash
# The fluid solver beside Clawpack's classic 2D solver (docs/performance.md "Against Clawpack"):
# alternating runs of the two programs, one thread pinned to one CPU, CPU time (user + sys), and
# peak resident memory from /usr/bin/time. Writes
#   OUT/bench.tsv    one line per run of the 400^2 four-quadrant problem: cell-updates per CPU
#                    second, simulated time per CPU second, Courant number per direction, peak RSS
#   OUT/vortex.tsv   one line per run and grid of the isentropic vortex: steps, CPU s, L1 error
#   OUT/table.md     medians, ranges and the per-pair ratios; the CPU seconds each code takes to
#                    a common vortex error, interpolated in log-log between the grids that bracket
#                    it (targets: each code's errors on its grids that the other's curve brackets)
#
#   bash scripts/against_clawpack.sh --claw-bin PATH [--pairs N] [--steps S] [--n LIST]
#        [--problems bench,vortex] [--cpu C] [--out DIR] [--build DIR]
#        [--limiter LIST] [--cfl LIST] [--integrator LIST]
#
# Defaults: 5 pairs, 20 timed Clawpack steps, vortex grids 32,64,128,256, both problems, CPU 1,
# OUT a new temporary folder, BUILD build/ (bench_fluid and accuracy are built there); thinfsi
# with its defaults (van_leer, CFL 0.8, midpoint_rk2). Comma-separated lists of limiters, CFL
# numbers and time integrators run every combination on thinfsi's side, each as a code of its own
# ("thinfsi mc midpoint_rk2 cfl 1") in every pair beside the same Clawpack runs. The bench problem
# runs bench_fluid's roe/ (van_leer), roe_mc/ and roe_koren/ lines, at bench_fluid's CFL and
# integrator (its simulated time per second scales with the CFL at the same cost a step).
#
# This script holds no Clawpack code and neither fetches nor builds Clawpack. PATH is a program
# the user builds around Clawpack's claw2 (bench/clawpack/: our driver, its Makefile, and the
# Clawpack files it needs; docs/performance.md "Against Clawpack"):
#   PATH bench N STEPS   the problem of bench_fluid on N^2 cells, 5 untimed steps, then STEPS timed
#                        ones; prints a tab-separated header line and one line with at least the
#                        columns cpu_s, cell_updates_per_s, sim_time_per_s, mean_courant
#   PATH vortex N        the vortex of bench/fluid/accuracy.cpp on N^2 cells to t = 10; prints a
#                        header and one line with at least n, steps, cpu_s, l1_rho
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/deploy/cli.sh"
usage="scripts/against_clawpack.sh --claw-bin PATH [--pairs N] [--steps S] [--n LIST] [--problems bench,vortex] [--cpu C] [--out DIR] [--build DIR] [--limiter LIST] [--cfl LIST] [--integrator LIST]"
cli_standard "$usage" "$@"
source "$root/scripts/lib/alternate.sh"
claw="" pairs=5 steps=20 grids=32,64,128,256 problems=bench,vortex cpu=1 out="" build=$root/build
limiters=van_leer cfls=0.8 integrators=midpoint_rk2
while [[ $# -gt 0 ]]; do
  case $1 in
    --claw-bin) claw=$2; shift 2 ;;
    --pairs) pairs=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --n) grids=$2; shift 2 ;;
    --problems) problems=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --limiter) limiters=$2; shift 2 ;;
    --cfl) cfls=$2; shift 2 ;;
    --integrator) integrators=$2; shift 2 ;;
    *) cli_unknown scripts/against_clawpack.sh "$1" ;;
  esac
done
name=scripts/against_clawpack.sh
[[ -n $claw && -x $claw ]] ||
  { echo "$name: --claw-bin '$claw' is not an executable; build a driver around Clawpack's claw2 (docs/performance.md \"Against Clawpack\") and pass its path" >&2; exit 2; }
alternate_count "$name" --pairs "$pairs" 1
alternate_count "$name" --steps "$steps" 1
alternate_count "$name" --cpu "$cpu" 0
((cpu < $(nproc --all))) ||
  { echo "$name: --cpu $cpu is not a CPU of this machine (0 to $(($(nproc --all) - 1)))" >&2; exit 2; }
[[ $grids =~ ^[0-9]+(,[0-9]+)*$ ]] ||
  { echo "$name: --n '$grids' is not a comma-separated list of cell counts (e.g. 32,64,128,256)" >&2; exit 2; }
for p in ${problems//,/ }; do
  [[ $p == bench || $p == vortex ]] ||
    { echo "$name: --problems: unknown problem '$p'; the problems are bench, vortex" >&2; exit 2; }
done
for l in ${limiters//,/ }; do
  [[ $l == van_leer || $l == mc || $l == koren ]] ||
    { echo "$name: --limiter: unknown limiter '$l'; the limiters are van_leer, mc, koren" >&2; exit 2; }
done
[[ $cfls =~ ^[0-9.]+(,[0-9.]+)*$ ]] ||
  { echo "$name: --cfl '$cfls' is not a comma-separated list of numbers in (0, 1] (e.g. 0.8,1)" >&2; exit 2; }
[[ $integrators =~ ^[a-z0-9_]+(,[a-z0-9_]+)*$ ]] ||
  { echo "$name: --integrator '$integrators' is not a comma-separated list (midpoint_rk2, ssp_rk2, ssp_rk3)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "$name: /usr/bin/time is missing (Debian package time)" >&2; exit 2; }
[[ -n $out ]] || out=$(mktemp -d)
mkdir -p "$out"
cmake --build "$build" --target bench_fluid accuracy -j2 >/dev/null
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
bench_filter='^roe/n:400/threads:1/'
[[ $limiters == van_leer ]] || bench_filter='^roe(_mc|_koren)?/n:400/threads:1/'
printf 'pair\tcode\tcell_updates_per_s\tsim_time_per_s\tcourant_per_dir\tcpu_s_per_step\tmax_rss_kib\tprocess_cpu_s\n' > "$out/bench.tsv"
printf 'pair\tcode\tn\tsteps\tcpu_s\tl1_rho\n' > "$out/vortex.tsv"

# timed RUN...: runs it pinned, its stdout into $out/run.out, "max_rss_kib user sys" into $out/run.time
timed() {
  local status=0
  /usr/bin/time -o "$out/run.time" -f '%M %U %S' taskset -c "$cpu" "$@" > "$out/run.out" \
    2> "$out/run.err" || status=$?
  if ((status != 0)); then
    tail -5 "$out/run.err" >&2
    echo "$name: '$*' failed (exit $status); its output is in $out/run.out" >&2
    exit 1
  fi
}
# total_cpu: user + sys seconds of the last timed run (set-up included)
total_cpu() { awk '{printf "%.3f", $2 + $3}' "$out/run.time"; }
# column NAME FILE: the value of column NAME in the line after the header of a tab-separated output
column() {
  awk -F'\t' -v k="$1" '!h && $0 ~ k {for (i = 1; i <= NF; ++i) if ($i == k) c = i; h = 1; next}
                        h && c {gsub(/ /, "", $c); print $c; exit}' "$2"
}

bench_thinfsi() {
  timed "$build/bin/bench_fluid" --benchmark_filter="$bench_filter" --benchmark_format=csv
  awk -F, -v p="$1" -v rss="$(cut -d' ' -f1 "$out/run.time")" -v tot="$(total_cpu)" '
    NR == 1 {for (i = 1; i <= NF; ++i) {gsub(/"/, "", $i); c[$i] = i}; next}
    $1 ~ /roe(_mc|_koren)?\/n:400/ {
      code = $1 ~ /roe_mc/ ? "thinfsi mc" : $1 ~ /roe_koren/ ? "thinfsi koren" : "thinfsi van_leer"
      if (index("," lims ",", "," substr(code, 9) ",") == 0) next
      printf "%s\t%s\t%s\t%s\t%s\t%.6g\t%s\t%s\n", p, code, $c["cell_updates_per_s"],
      $c["sim_time_per_s"], $c["courant_per_dir"], $c["cpu_time"] * 1e-3, rss, tot}' \
    lims="$limiters" "$out/run.out" >> "$out/bench.tsv"
}
bench_claw() {
  timed "$claw" bench 400 "$steps"
  local f=$out/run.out rate
  rate=$(column cell_updates_per_s "$f")
  printf '%s\tclawpack\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$rate" "$(column sim_time_per_s "$f")" \
    "$(column mean_courant "$f")" "$(awk -v r="$rate" 'BEGIN {printf "%.6g", 160000 / r}')" \
    "$(cut -d' ' -f1 "$out/run.time")" "$(total_cpu)" >> "$out/bench.tsv"
}
vortex_thinfsi() {
  timed "$build/bin/accuracy" --problems vortex --n "$grids" --limiter "$limiters" --cfl "$cfls" \
    --integrator "$integrators"
  awk -F'\t' -v p="$1" '$1 == "vortex" {
      printf "%s\tthinfsi %s %s cfl %s\t%s\t%s\t%s\t%s\n", p, $3, $4, $5, $6, $7, $8, $10}' \
    "$out/run.out" >> "$out/vortex.tsv"
}
vortex_claw() {
  local n
  for n in ${grids//,/ }; do
    timed "$claw" vortex "$n"
    printf '%s\tclawpack\t%s\t%s\t%s\t%s\n' "$1" "$(column n "$out/run.out")" \
      "$(column steps "$out/run.out")" "$(column cpu_s "$out/run.out")" \
      "$(column l1_rho "$out/run.out")" >> "$out/vortex.tsv"
  done
}
# One pair: both codes, the first of them alternating from pair to pair so that a drift of the
# machine's speed within a pair does not favour one code.
pair() {
  local i=$1 p first=thinfsi second=claw
  ((i % 2 == 0)) && first=claw second=thinfsi
  for p in ${problems//,/ }; do
    "${p}_$first" "$i"
    "${p}_$second" "$i"
  done
  echo "$name: pair $i of $pairs done ($(date -u +%H:%M:%S) UTC)" >&2
}
for ((i = 1; i <= pairs; ++i)); do pair "$i"; done
rm -f "$out/run.out" "$out/run.time" "$out/run.err"

machine=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
python3 - "$out" "$machine" "$cpu" > "$out/table.md" <<'PY'
import collections, math, statistics as st, sys
out, machine, cpu = sys.argv[1:4]
def read(name):
    lines = open(f"{out}/{name}").read().split('\n')
    head = lines[0].split('\t')
    return [dict(zip(head, l.split('\t'))) for l in lines[1:] if l]
def span(xs, fmt):
    return f"{fmt(st.median(xs))} ({fmt(min(xs))}-{fmt(max(xs))})"
print(f"CPU: {machine}; one thread pinned to CPU {cpu}; CPU time (user + sys).")
bench = read("bench.tsv")
def thinfsi_codes(rows):  # in the order of their first line
    return list(dict.fromkeys(r["code"] for r in rows if r["code"] != "clawpack"))
if bench:
    by = collections.defaultdict(dict)  # pair -> code -> row
    for r in bench:
        by[int(r["pair"])][r["code"]] = {k: float(v) for k, v in r.items() if k not in ("pair", "code")}
    for code in thinfsi_codes(bench):
        pairs = [p for p in sorted(by) if code in by[p] and "clawpack" in by[p]]
        print(f"\n400^2 four-quadrant problem, {code}, {len(pairs)} pairs (median, range):\n")
        print("| | thinfsi | Clawpack | thinfsi / Clawpack (per pair: median, range) |")
        print("|---|---|---|---|")
        for key, label, fmt in (
                ("cell_updates_per_s", "M cell-updates / CPU s", lambda x: f"{x * 1e-6:.2f}"),
                ("sim_time_per_s", "simulated time / CPU s", lambda x: f"{x:.4f}"),
                ("courant_per_dir", "Courant number per direction", lambda x: f"{x:.3f}"),
                ("max_rss_kib", "peak RSS, KiB", lambda x: f"{x:.0f}")):
            t = [by[p][code][key] for p in pairs]
            c = [by[p]["clawpack"][key] for p in pairs]
            q = [a / b for a, b in zip(t, c)]
            print(f"| {label} | {span(t, fmt)} | {span(c, fmt)} | {span(q, lambda x: f'{x:.2f}')} |")
vortex = read("vortex.tsv")
if vortex:
    runs = collections.defaultdict(lambda: collections.defaultdict(list))  # code -> n -> rows
    for r in vortex:
        runs[r["code"]][int(r["n"])].append((int(r["pair"]), float(r["cpu_s"]), float(r["l1_rho"]), int(r["steps"])))
    codes = thinfsi_codes(vortex)
    print("\nIsentropic vortex to t = 10, L1 error of density / median CPU s (range) / steps:\n")
    grids = sorted(set(n for code in runs for n in runs[code]))
    print("| code | " + " | ".join(f"{n}^2" for n in grids) + " |")
    print("|---|" + "---|" * len(grids))
    curve = {}
    for code in codes + ["clawpack"]:
        cells, pts = [], []
        for n in grids:
            rows = runs[code].get(n, [])
            if not rows:
                cells.append("-"); continue
            cpus = [c for _, c, _, _ in rows]
            e = rows[0][2]
            pts.append((n, e, st.median(cpus)))
            cells.append(f"{e:.3e} / {span(cpus, lambda x: f'{x:.3g}')} / {rows[0][3]}")
        curve[code] = pts
        print(f"| {code} | " + " | ".join(cells) + " |")
    def cpu_at(pts, target):
        for (n0, e0, c0), (n1, e1, c1) in zip(pts, pts[1:]):
            if (e0 - target) * (e1 - target) <= 0 and e0 != e1:
                s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
                return math.exp(math.log(c0) + s * (math.log(c1) - math.log(c0)))
        return None
    def pair_curve(code, p):
        return [(n, rows[0][2], c) for n in grids for rows in [runs[code].get(n, [])]
                for q, c, _, _ in rows if q == p]
    pairs = sorted(set(q for code in runs for n in runs[code] for q, *_ in runs[code][n]))
    print("\nCPU seconds to a common error (log-log interpolation between the grids that bracket it;"
          " the median CPU times, and the ratio of each pair):\n")
    print("| thinfsi scheme | target L1 error (whose grid) | thinfsi CPU s | Clawpack CPU s | Clawpack / thinfsi (per pair: median, range) |")
    print("|---|---|---|---|---|")
    for code in codes:
        for who in (code, "clawpack"):
            for n, e, _ in curve.get(who, []):
                a, b = cpu_at(curve.get(code, []), e), cpu_at(curve.get("clawpack", []), e)
                if not (a and b):
                    continue
                q = [cpu_at(pair_curve("clawpack", p), e) / cpu_at(pair_curve(code, p), e)
                     for p in pairs if cpu_at(pair_curve("clawpack", p), e) and cpu_at(pair_curve(code, p), e)]
                whose = "thinfsi" if who == code else "clawpack"
                print(f"| {code[8:]} | {e:.3e} ({whose} {n}^2) | {a:.3g} | {b:.3g} | {span(q, lambda x: f'{x:.2f}')} |")
PY
cat "$out/table.md"
echo "$name: the runs and the table are in $out"
