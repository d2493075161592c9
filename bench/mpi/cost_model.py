#!/usr/bin/env python3
"""The cost model of docs/performance.md, "Scaling": the step of the slowest rank (one holding
rod cells) of the fluid on N = P x Q ranks, and the parallel efficiency T_1 / (N T_N).

    bench/mpi/cost_model.py                 # each rank keeps its band window; the vertical rod
    bench/mpi/cost_model.py --angle 20      # a rod at 20 degrees to the nearest axis
    bench/mpi/cost_model.py --whole-band    # as before: every rank built and extrapolated the band
    bench/mpi/cost_model.py --memory        # the memory of a rank and of rank 0 while it writes
    bench/mpi/cost_model.py --windows W.csv # each rank's band as the code builds it for a rod
                                            # of any shape (build/bin/bench_band_windows);
                                            # --times: with the times it measured
    bench/mpi/cost_model.py --costs C.json  # (with any of the above) calibrate.py's costs

The same model as fluid_service/parallel/process_grid.cpp (model_step_seconds), which picks the
default process grid: the split whose slowest rank's step is shortest ("weighed" below).
Constants: one core's costs a cell, from one run of bench/mpi/calibrate.py (bench_fluid and
bench_ghost; --costs JSON takes another run's), and a network of latency alpha and bandwidth beta.
"""
import argparse
import csv
import json
import math
import re
import sys

ALPHA, BETA = 2e-6, 12.5e9  # s, bytes/s
NX, NY = 7354, 13576  # 10^8 cells, the paper's domain at h = 0.71 mm
ROD_LENGTH, ROD_WIDTH, THICKNESS = 1414, 0, 4.2  # the 1 m rod in cells (vertical); h_s in cells
BAND_CELLS = 4  # ghost::GhostOptions::band_cells
# One core's costs, all from one run of bench/mpi/calibrate.py (the same as process_grid.cpp's;
# --costs FILE takes another run's): the fluxes and update of a cell and stage, a corrected
# residual a cell and stage, an extrapolation and a rebuild a band cell; packing a band cell.
T_CELL, T_GHOST, T_EXTRAPOLATE, T_REBUILD = 22.7e-9, 66e-9, 15.9e-9, 110e-9
T_REGATHER = 7.5e-9  # a band cell, a step's first stage: the gather, no extrapolation
T_PLAN = 8.8e-9  # a band exchange's plan, a window cell, once a move (calibrate.py)
T_PACK = 1.8e-9  # a band cell sent or taken, each share (packed or unpacked; calibrate.py)
T_JOIN = 0.43e-6  # a join of two runs' row sums at a round of their gather (calibrate.py)


def share_parts(n, peers, moved, plan, pack):
    """A step's band exchange on a rank of N: four shares (after the move, at each stage, after
    the step) of the band cells it sends and takes (`moved`, both ways) with `peers` ranks, each
    packed and unpacked in `pack` seconds, and once a move the windows' allgather and the plan,
    `plan` seconds (MpiTeam::share_band)."""
    if n == 1:
        return 0.0
    shares = 4 * (peers * ALPHA + 32 * moved / BETA + pack)
    return shares + ALPHA * math.log2(n) + 16 * n / BETA + plan


def timed(row, key):
    """A bench_band_windows time, or None where the CSV has none (older, or --rank: -1)."""
    value = row.get(key)
    return None if value in (None, "", "-1") else float(value)


def one_core_step():
    """T_1: the step of the whole grid on one core, its band and corrected cells included."""
    cells = (THICKNESS + 2 * BAND_CELLS) * ROD_LENGTH
    return (2 * T_CELL * NX * NY + 2 * T_GHOST * 0.64 * cells +
            (2 * T_EXTRAPOLATE + T_REGATHER + T_REBUILD) * cells)


T_1 = one_core_step()


def use_costs(path):
    """The costs a cell of a calibrate.py run, and T_1 from them."""
    global T_CELL, T_GHOST, T_EXTRAPOLATE, T_REGATHER, T_REBUILD, T_PLAN, T_PACK, T_JOIN, T_1
    try:
        with open(path) as f:
            c = json.load(f)
        T_CELL, T_GHOST = float(c["t_cell"]), float(c["t_ghost"])
        T_EXTRAPOLATE, T_REBUILD = float(c["t_extrapolate"]), float(c["t_rebuild"])
        T_REGATHER = float(c["t_regather"])
        T_PLAN, T_PACK = float(c["t_plan"]), float(c["t_pack"])
        T_JOIN = float(c.get("t_join", T_JOIN))  # (older runs measured none: this machine's)
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"cost_model: --costs {path}: {e} (make it with bench/mpi/calibrate.py)")
    T_1 = one_core_step()
    return c.get("cpu", "")


def common_parts(p, q):
    """The parts of a rank's step that do not depend on the rod."""
    n = p * q
    cols, rows = NX / p, NY / q
    compute = 2 * T_CELL * NX * NY / n
    halo = 2 * (2 * (ALPHA + 64 * (rows + 4) / BETA) + 2 * (ALPHA + 64 * (cols + 4) / BETA))
    # the rows' sums along each row of blocks, then up a tree to rank 0 with each rank's dt_CFL,
    # each hop a RowTree of at most 2 log2 NY nodes of 96 bytes, joined on the way (T_JOIN)
    sums = (p * (ALPHA + 96 * rows / BETA) +
            math.log2(n) * (ALPHA + T_JOIN + 2 * 96 * math.log2(NY) / BETA))
    # the step's other collectives, as counted on a run (bench/mpi/count_collectives.sh): 2 calls
    # from rank 0 (one broadcast of 8192 bytes each, CallMessage: ADVANCE, SET_INTERFACE with its
    # pressure query) and the pressures' gather with a word of each rank (a tree of messages,
    # fluid_parallel::tree_gather; as process_grid.cpp); no vote after the stages and no
    # agreement after the calls, the gathers bring each rank's outcome to rank 0
    other = 3 * ALPHA * math.log2(n) + 2 * 8192 * math.log2(n) / BETA + 8 * n / BETA
    return compute, halo, sums, other


def step(p, q, whole_band=False, angle=0.0):
    n = p * q
    cols, rows = NX / p, NY / q
    compute, halo, sums, other = common_parts(p, q)
    across = THICKNESS + 2 * BAND_CELLS  # the band's cells across the rod
    cells = across * ROD_LENGTH  # B, about 17 300
    corrected = 0.64 * cells  # C, about 11 000
    crossed = max(1.0, ROD_WIDTH / cols, ROD_LENGTH / rows)  # blocks the rod crosses
    ghost = 2 * T_GHOST * corrected / crossed
    if whole_band:  # every rank: an allgather of the band, the whole band extrapolated, rebuilt
        band = 4 * (ALPHA * math.log2(n) + 32 * cells / BETA + T_PACK * cells)
        band += (2 * T_EXTRAPOLATE + T_REGATHER + T_REBUILD) * cells  # (and the rebuild's own)
    else:  # the window: the rod's part in the block and a margin at each end (process_grid.cpp)
        radius = 0.5 * THICKNESS + BAND_CELLS
        chain = 2 * radius / math.sin(math.radians(angle)) if angle > 0 else 0.0
        margin = min(ROD_LENGTH, max(3 * radius + 5, 2 * chain))
        window = min(cells, across * (ROD_LENGTH / crossed + 2 * margin))
        # the margin's cells, taken from the neighbours and as many sent to them, up to 8 of them
        shared = min(cells, across * 2 * margin)
        band = share_parts(n, 8, 2 * shared, T_PLAN * window, T_PACK * 2 * shared)
        # beside the rebuild's own extrapolation (T_REBUILD is a move_rod, which extrapolates the
        # flow after the step at the old place): after the move and at the second stage, and the
        # first stage's gather, which brings the bits of the one after the move
        band += (2 * T_EXTRAPOLATE + T_REGATHER + T_REBUILD) * window
    parts = dict(compute=compute, ghost=ghost, halo=halo, band=band, sums=sums, other=other)
    total = sum(parts.values())
    return parts, total, T_1 / (n * total)


def measured_step(path, times=False):
    """The step of the slowest rank from bench_band_windows' CSV: each rank's band window, the
    cells of it that other ranks send and its corrected cells, as the code builds them for the
    rod given there, with the model's costs a cell (the same terms as step()); with `times`, the
    band's extrapolations and move as bench_band_windows timed them instead (a move every step,
    a fresh window's build every GhostFluid::kFreshWindow = 32 of them)."""
    with open(path) as f:
        lines = f.read().splitlines()
    head = [x for x in lines if x.startswith("#")]
    m = head and re.search(r"(\d+) x (\d+) cells, (\d+) x (\d+) ranks", head[0])
    if not m or (int(m[1]), int(m[2])) != (NX, NY):
        sys.exit(f"cost_model: {path}: not bench_band_windows output for the {NX} x {NY} grid")
    p, q = int(m[3]), int(m[4])
    compute, halo, sums, other = common_parts(p, q)
    worst = None
    for r in csv.DictReader(x for x in lines if not x.startswith("#")):
        window, shared, corrected = (int(r[k]) for k in ("window_cells", "not_stored", "corrected"))
        # the ghost values each extrapolation solves: the closure of the block's reads (older
        # CSVs without the column: the whole window, one a cell)
        solved = int(r.get("extrapolated") or window)
        # the band exchange as the code plans it (older CSVs: up to 8 peers, the cells taken
        # from them as many as sent, the plan from T_PLAN)
        if r.get("peers") not in (None, "", "-1"):
            peers, moved = int(r["peers"]), int(r["sent"]) + int(r["received"])
        else:
            peers, moved = 8, 2 * shared
        plan, pack = T_PLAN * window, T_PACK * moved
        if times:  # the plan and the packing as timed, where the CSV has them
            plan, pack = timed(r, "plan_s") or plan, timed(r, "pack_s") or pack
        band = share_parts(p * q, peers, moved, plan, pack)
        if times:
            build, extrapolate, move = (float(r[k]) for k in ("build_s", "extrapolate_s", "move_s"))
            regather = timed(r, "regather_s") or extrapolate
            band += 2 * extrapolate + regather + move + (build - move) / 32  # (the move: a third)
        else:
            band += 2 * T_EXTRAPOLATE * solved + T_REGATHER * window + T_REBUILD * window
        parts = dict(compute=compute, ghost=2 * T_GHOST * corrected, halo=halo, band=band,
                     sums=sums, other=other)
        if worst is None or sum(parts.values()) > sum(worst[0].values()):
            worst = (parts, r)
    if worst is None:  # no rank holds rod cells
        worst = (dict(compute=compute, ghost=0, halo=halo, band=0, sums=sums, other=other), None)
    total = sum(worst[0].values())
    return (p, q), worst, total, T_1 / (p * q * total)


def step_of(path):
    """The step of the run whose rod shape a bench_band_windows output took ("# t = T, step N" of
    the structure output), or None."""
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            m = re.search(r"\bstep (\d+)", line)
            if m:
                return int(m[1])
    return None


def run_efficiency(n, runs):
    """T_1 / (N T_run) for a run whose steps take the slowest rank's T_N of the nearest sampled
    shape: `runs` the (step, T_N) of each shape; each stands for half the steps to the shape
    before it and half to the one after. None without step numbers or with fewer than 2 shapes."""
    if len(runs) < 2 or any(k is None for k, _ in runs):
        return None
    runs = sorted(runs)
    weights = [(runs[min(k + 1, len(runs) - 1)][0] - runs[max(k - 1, 0)][0]) / 2
               for k in range(len(runs))]
    steps = sum(weights)
    if steps <= 0:
        return None
    return T_1 * steps / (n * sum(w * t for w, (_, t) in zip(weights, runs)))


# Measured (docs/performance.md, "Memory per rank"): a process without a field, the bytes of a
# stored cell (the block and its halo), and rank 0's extra bytes a cell of the grid while it
# gathers a snapshot's fields and builds the file in memory.
PROCESS_BYTES, STORED_CELL_BYTES, WRITE_CELL_BYTES = 26 * 2**20, 146, 18


def memory(p, q):
    """Bytes of a rank, and of rank 0 while it writes a snapshot."""
    rank = PROCESS_BYTES + STORED_CELL_BYTES * (NX / p + 4) * (NY / q + 4)
    return rank, rank + WRITE_CELL_BYTES * NX * NY


def weighed(n, whole_band=False, angle=0.0):
    """The split the fluid service takes by default (the shortest step; the most even on a tie)."""
    splits = [(p, n // p) for p in range(1, n + 1) if n % p == 0 and NX // p >= 2 and NY // (n // p) >= 2]
    return min(splits, key=lambda s: (step(*s, whole_band, angle)[1], abs(s[0] - s[1])))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--whole-band", action="store_true")
    parser.add_argument("--angle", type=float, default=0.0,
                        help="the rod's angle to the nearest grid axis in degrees (0: the vertical "
                        "rod at rest, whose upwind chains stay across the band)")
    parser.add_argument("--memory", action="store_true",
                        help="the memory per rank (a table of its own)")
    parser.add_argument("--windows", nargs="+", metavar="CSV",
                        help="bench_band_windows outputs: one line each, its slowest rank")
    parser.add_argument("--times", action="store_true",
                        help="with --windows: the band's times as bench_band_windows measured them")
    parser.add_argument("--costs", metavar="JSON",
                        help="the costs a cell of a bench/mpi/calibrate.py run instead of the "
                        "built-in ones (with --times: one made beside the windows' run)")
    args = parser.parse_args()
    if args.costs:
        cpu = use_costs(args.costs)
        print(f"costs a cell from {args.costs} ({cpu}): t_c {1e9 * T_CELL:.1f} ns, t_g "
              f"{1e9 * T_GHOST:.1f} ns, t_e {1e9 * T_EXTRAPOLATE:.1f} ns, t_regather "
              f"{1e9 * T_REGATHER:.1f} ns, t_b {1e9 * T_REBUILD:.1f} ns, t_plan "
              f"{1e9 * T_PLAN:.1f} ns, t_pack {1e9 * T_PACK:.1f} ns; T_1 {T_1:.2f} s")
    if args.windows:
        shapes = {}
        print("| windows | P x Q | slowest rank: window, from others, corrected | compute | ghost | "
              "halo | band | sums | other | T_N | efficiency |")
        for path in args.windows:
            (p, q), (parts, r), total, eff = measured_step(path, args.times)
            cells = (f"{r['rank']}: {r['window_cells']}, {r['not_stored']}, {r['corrected']}"
                     if r else "none")
            ms = " | ".join(f"{1e3 * v:.2f} ms" for v in parts.values())
            print(f"| {path} | {p}x{q} | {cells} | {ms} | {1e3 * total:.2f} ms | {100 * eff:.0f} % |")
            shapes.setdefault((p, q), []).append((step_of(path), total))
        for (p, q), runs in shapes.items():
            eff = run_efficiency(p * q, runs)
            if eff is not None:
                print(f"the run on {p}x{q}: {100 * eff:.1f} % (T_1 / (N T_N) over its steps, each "
                      f"of the {len(runs)} shapes standing for the steps half way to its "
                      f"neighbours)")
        return
    rows = []
    for n, grids in [(64, [(8, 8), (1, 64)]), (1024, [(32, 32), (16, 64), (1, 1024)]),
                     (16384, [(128, 128), (64, 256)])]:
        best = weighed(n, args.whole_band, args.angle)
        for g in grids + ([best] if best not in grids else []):
            rows.append((g, "weighed" if g == best else ""))
    if args.memory:
        print("| N | P x Q | a rank | rank 0 while it writes a snapshot |")
        for (p, q), note in rows:
            rank, writing = memory(p, q)
            name = f"{p}x{q}" + (f" ({note})" if note else "")
            print(f"| {p * q} | {name} | {rank / 1e9:.3f} GB | {writing / 1e9:.1f} GB |")
        return
    print("| N | P x Q | compute | ghost | halo | band | sums | other | T_N | efficiency |")
    for (p, q), note in rows:
        parts, total, eff = step(p, q, args.whole_band, args.angle)
        ms = " | ".join(f"{1e3 * v:.2f} ms" for v in parts.values())
        name = f"{p}x{q}" + (f" ({note})" if note else "")
        print(f"| {p * q} | {name} | {ms} | {1e3 * total:.2f} ms | {100 * eff:.0f} % |")


if __name__ == "__main__":
    main()
