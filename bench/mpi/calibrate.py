#!/usr/bin/env python3
"""The cost model's costs a cell (bench/mpi/cost_model.py, fluid_service/parallel/process_grid.cpp),
measured now on this machine, one thread, in one go: the fluxes and update of a cell and stage
(bench_fluid's Roe step on the 400 x 400 four-quadrant problem), the ghost fluid's corrected
residual, extrapolation, regather and rebuild (bench_ghost on the 340 x 200 plate: 804 corrected cells,
1844 band cells) and the plan of a band window's exchange (bench_band_windows: the paper's rod at
20 degrees on 2 x 512 blocks of the 10^8-cell grid, the median rank's, a window cell), and the
packing of a share's cells (the same ranks, a cell sent or taken), and rank 0's joins of the row
sums' gather (bench_row_sums_join on 2 x 512 ranks of that grid, a join). A VM's speed drifts by tens of percent within minutes, so the model's parts
are only consistent when they come from one such run (docs/performance.md, "Scaling").

    bench/mpi/calibrate.py [--build DIR] > costs.json      # then cost_model.py --costs costs.json

Run it pinned as the other measurements are (taskset -c 1 ...). Prints JSON: the CPU, t_cell,
t_ghost, t_extrapolate, t_regather, t_rebuild, t_plan, t_pack and t_join in seconds. Exit 2 when a benchmark is missing or fails.
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def run(binary, pattern):
    if not os.access(binary, os.X_OK):
        sys.exit(f"calibrate: no {binary} (cmake --build build --target "
                 f"{os.path.basename(binary)})")
    out = subprocess.run([binary, f"--benchmark_filter={pattern}", "--benchmark_format=json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"calibrate: {binary} failed ({out.returncode}): {out.stderr.strip()[-400:]}")
    return json.loads(out.stdout)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.environ.get("THINFSI_BUILD_DIR", "build"),
                        help="the build folder (default: $THINFSI_BUILD_DIR or build)")
    args = parser.parse_args()
    fluid = run(os.path.join(args.build, "bin", "bench_fluid"), "^roe/n:400/threads:1")
    ghost = run(os.path.join(args.build, "bin", "bench_ghost"),
                "BM_StepGhost|BM_BandBuild|BM_Extrapolate|BM_Regather|BM_GhostFluxes")
    roe = next(b for b in fluid["benchmarks"] if b["name"].startswith("roe/n:400/threads:1"))
    per = {b["name"]: b for b in ghost["benchmarks"]}
    unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

    def seconds(name):  # a benchmark's CPU time per iteration
        return per[name]["cpu_time"] * unit[per[name]["time_unit"]]

    # the band exchange's plan (fluid_parallel::make_band_plan) of the ranks of 2 x 512 blocks
    # of the 10^8-cell grid that hold the paper's rod at 20 degrees, a window cell
    windows = os.path.join(args.build, "bin", "bench_band_windows")
    if not os.access(windows, os.X_OK):
        sys.exit(f"calibrate: no {windows} (cmake --build build --target bench_band_windows)")
    out = subprocess.run([windows, "--process-grid", "2x512", "--angle", "20", "--repeats", "3"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"calibrate: {windows} failed ({out.returncode}): {out.stderr.strip()[-400:]}")
    ranks = list(csv.DictReader(x for x in out.stdout.splitlines() if not x.startswith("#")))
    plans = sorted(float(r["plan_s"]) / int(r["window_cells"]) for r in ranks)
    packs = sorted(float(r["pack_s"]) / (int(r["sent"]) + int(r["received"])) for r in ranks
                   if int(r["sent"]) + int(r["received"]) > 0)
    # rank 0's joins of the row sums' gather on 2 x 512 ranks of that grid, a join
    joins = run(os.path.join(args.build, "bin", "bench_row_sums_join"), "^BM_RankZeroJoins/2/512/")
    j = joins["benchmarks"][0]
    t_join = j["cpu_time"] * unit[j["time_unit"]] / j["rounds"]
    step = per["BM_StepGhost"]
    corrected, band = step["corrected"], step["band_cells"]
    costs = {
        "cpu": fluid["context"].get("cpu_model", "") or ghost["context"].get("cpu_model", ""),
        # a cell-update is a whole RK2 step: two stages
        "t_cell": 1.0 / (2.0 * roe["cell_updates_per_s"]),
        "t_ghost": seconds("BM_GhostFluxes") / corrected,  # a corrected cell and stage
        "t_extrapolate": seconds("BM_Extrapolate") / band,  # a band cell, each extrapolation
        "t_regather": seconds("BM_Regather") / band,  # a band cell, a step's first stage
        "t_rebuild": seconds("BM_BandBuild") / band,  # a band cell, each move (with its own)
        "t_plan": plans[len(plans) // 2],  # a window cell, each move: the median rank's
        "t_pack": packs[len(packs) // 2],  # a cell sent or taken, each share: the median's
        "t_join": t_join,  # rank 0's join of two runs' row sums, each round of their gather
    }
    json.dump(costs, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
