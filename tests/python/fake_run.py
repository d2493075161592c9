"""A small run folder written from known numbers, for the tests of the run reader and the plots.

Two snapshots on a 4 x 3 grid (faces x = 0, 0.5, 1, 1.5, 2 and y = 0, 1, 2, 3) whose fields are
p = 1 + 10 j + i (i the x index, j the y index) at the first and twice that at the second; a
rod of 5 points from (1, 0.5) to (1, 2.5), moved by 0.1 k along x at output k; a history of one
held and three coupled steps; a summary with a "plate" block.
"""
import json
import os

import h5py
import numpy as np

XF = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
YF = np.array([0.0, 1.0, 2.0, 3.0])
TIMES = [0.25, 0.5]  # the snapshots' (fluid) times
HISTORY = """phase,step,time,dt,dt_fluid,dt_b,dt_structure,limiter,max_speed,residual,kinetic,strain,external_work,fx,fy
held,1,0.25,0.25,0.25,inf,inf,fluid,0,0.5,0,0,0,1,2
coupled,1,0.0625,0.0625,0.1,0.0625,inf,interface,2,,3,4,7.5,1,2
coupled,2,0.125,0.0625,0.1,0.0625,inf,interface,2,,4,5,9,1,2
coupled,3,0.25,0.125,0.125,inf,inf,output time,0,,5,6,11,1,2
"""
SUMMARY = {"steps": 3, "held_steps": 1, "plate": {
    "alpha_deg": 18.0, "mach": 1.8, "lift": 1.5, "lift_exact": 1.57588, "lift_error_percent": -4.8,
    "p_windward_exact": 2.5515, "p_leeward_exact": 0.3453}}


def pressure(k):
    j, i = np.mgrid[0:3, 0:4]
    return (1.0 + 10.0 * j + i) * (k + 1)


def rod(k):
    y = np.linspace(0.5, 2.5, 5)
    return np.column_stack([np.full(5, 1.0 + 0.1 * k), y])


def write(folder):
    os.makedirs(folder, exist_ok=True)
    for k, t in enumerate(TIMES):
        with h5py.File(os.path.join(folder, f"fields_{k:06d}.h5"), "w") as f:
            f.attrs["time"], f.attrs["step"], f.attrs["gamma"] = t, 10 * k, 1.4
            f["grid/x"], f["grid/y"] = XF, YF
            p = pressure(k)
            f["fields/p"], f["fields/rho"] = p, np.ones_like(p)
            f["fields/u"], f["fields/v"] = np.full_like(p, 2.0), np.zeros_like(p)
            f["fields/mach"] = np.full_like(p, 1.5)
            f["rod/points"] = rod(k)
        with open(os.path.join(folder, f"out_{k:05d}.structure.csv"), "w") as f:
            f.write(f"# t = {t - 0.25!r}, step {10 * k}\nx,y,theta,vx,vy,omega\n")
            for x, y in rod(k):
                f.write(f"{x!r},{y!r},0.0,{0.4 * k!r},0.0,0.0\n")
    with open(os.path.join(folder, "fields_000002.h5.partial"), "w") as f:
        f.write("being written")  # never read
    with open(os.path.join(folder, "history.csv"), "w") as f:
        f.write(HISTORY)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(SUMMARY, f)
    return folder
