#!/usr/bin/env python3
"""The plate's lift recomputed with other windows of the tip treatment (docs/validation.md, "The
tail on 680 x 400").

Usage: scripts/plate_window_refit.py RUN_DIR [RUN_DIR ...]

Reads faces.csv of plate_run --out folders of uniform runs (no --refine-levels), takes the
untreated face samples (sample_windward, sample_leeward) and, for each window law below and a
least-squares fit of degree 1 and 2, replaces each face's samples within W cells of each tip by
the fit through its samples at W to 2 W cells, extended to the tip. Prints the lift error of each
run (percent of the exact lift) and the rates between successive runs. The law's W is in cells of
the run's grid; n is the rod's length in cells.

The fit uses every sample in [W, 2 W] (the code's tip treatment, GhostFluid::load_pressures, fits
five points interpolated over the same interval), so the "log +4" row is close to, not the same as,
the runs' own lifts. scripts/plate_window_spans.py fits as the code does (and reproduces the
runs' lifts), over other spans and from the time means of plate_run --average-from.
"""
import csv
import math
import os
import sys

import numpy as np

LAWS = {
    "log +4 (the code's)": lambda n: 12 + 4 * max(0.0, math.log2(n / 50)),
    "log +6": lambda n: 12 + 6 * max(0.0, math.log2(n / 50)),
    "log +8": lambda n: 12 + 8 * max(0.0, math.log2(n / 50)),
    "12 (n / 50)^(1/2)": lambda n: 12 * math.sqrt(max(1.0, n / 50)),
    "12 (n / 50)^(1/3)": lambda n: 12 * max(1.0, n / 50) ** (1 / 3),
}


def load(run):
    path = os.path.join(run, "faces.csv")
    if not os.path.exists(path):
        sys.exit(f"plate_window_refit: {run} has no faces.csv (a plate_run --out folder?)")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plate_window_refit: {path} has no rows")
    if any(int(r.get("level", "0") or 0) > 0 for r in rows):
        sys.exit(f"plate_window_refit: {run} is a refined run; give uniform runs")
    s = np.array([float(r["s"]) for r in rows])
    pw = np.array([float(r["sample_windward"]) for r in rows])
    pl = np.array([float(r["sample_leeward"]) for r in rows])
    return s, pw, pl, float(rows[0]["p_windward_exact"]), float(rows[0]["p_leeward_exact"]), len(rows) // 2


def treated(s, p, cells, w, degree):
    out = p.copy()
    for d in (s * cells, (1 - s) * cells):  # cells from the leading edge, from the trailing edge
        fit = (d >= w) & (d <= 2 * w)
        if fit.sum() < degree + 2:
            continue
        out[d < w] = np.polyval(np.polyfit(d[fit], p[fit], degree), d[d < w])
    return out


def error(run, law, degree):
    s, pw, pl, ew, el, cells = load(run)
    w = law(cells)
    e = np.mean((treated(s, pw, cells, w, degree) - ew) - (treated(s, pl, cells, w, degree) - el))
    return 100 * e / (ew - el), w


def main():
    runs = sys.argv[1:]
    if not runs or runs[0] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if runs else 2)
    for degree in (1, 2):
        for name, law in LAWS.items():
            res = [error(r, law, degree) for r in runs]
            errs = [e for e, _ in res]
            rates = [f"{math.log2(a / b):.2f}" if a * b > 0 else "-" for a, b in zip(errs, errs[1:])]
            print(f"degree {degree}, W = {name}: W " + ", ".join(f"{w:.1f}" for _, w in res) +
                  "; error % " + " ".join(f"{e:+.4f}" for e in errs) + "; rates " + " ".join(rates))


if __name__ == "__main__":
    main()
