#!/usr/bin/env python3
"""Split of a plate run's lift error along the chord (docs/validation.md, "What limits the rate").

Usage: scripts/plate_error_split.py [--mean] [--cells E1,E2,...] RUN_DIR [RUN_DIR ...]

Reads faces.csv of each plate_run --out folder (the face pressures the lift is integrated from,
two points a cell; with --refine-levels the points are closer on the refined levels, and each
counts with its share of the chord) and prints, in percent of the exact lift, the
error of the leading-edge 5 % of the chord, of the middle 90 % and of the trailing-edge 5 %, each
split into its windward and leeward parts.

--cells E1,E2,...: instead, the error by distance from the leading edge in cells, in the bins
[0, E1), [E1, E2), ... and [En, the trailing edge] (cells of the base grid): a part of the error that lies at the same
distance in cells on every grid (a feature the scheme spreads over a number of cells) falls by
half with each halving of h (first order); one that converges at second order, by four.

--mean: the time means of the face pressures (the mean_* columns of a run with plate_run
--average-from T) instead of those at the run's last time: for a flow that does not settle.
"""
import csv
import math
import os
import sys


def load(run):
    """The rows of faces.csv, the exact pressure difference, each row's share of the chord, and
    the rod's length in cells of the base grid."""
    with open(os.path.join(run, "faces.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plate_error_split: {run}/faces.csv has no rows")
    exact = sum(float(r["p_windward_exact"]) - float(r["p_leeward_exact"]) for r in rows) / len(rows)
    s = [float(r["s"]) for r in rows]
    n = len(s)
    # each point's share: from the midpoint to its left neighbour to the one to its right (1 / n
    # for the equally spaced points of a run without refinement)
    cuts = [0.0] + [0.5 * (a + b) for a, b in zip(s, s[1:])] + [1.0]
    weights = [b - a for a, b in zip(cuts, cuts[1:])]
    cells = n // 2
    if any(int(r.get("level", "0") or 0) > 0 for r in rows):
        with open(os.path.join(run, "summary.csv")) as f:
            summary = next(csv.DictReader(f))
        h = max(1.7 / float(summary["nx"]), 1.0 / float(summary["ny"]))
        length = 1.0 / math.cos(math.radians(float(summary["alpha"])))
        cells = math.ceil(length / h)
    return rows, exact, weights, cells


PREFIX = ""  # "mean_" with --mean: the time-mean columns


def errors(r):
    """(windward, leeward) contributions of one point to the lift error, per unit weight."""
    return (float(r[PREFIX + "p_windward"]) - float(r["p_windward_exact"]),
            -(float(r[PREFIX + "p_leeward"]) - float(r["p_leeward_exact"])))


def split(run):
    rows, exact, weights, _ = load(run)
    parts = {"le": [0.0, 0.0], "mid": [0.0, 0.0], "te": [0.0, 0.0]}
    for r, wt in zip(rows, weights):
        s = float(r["s"])
        key = "le" if s < 0.05 else ("te" if s > 0.95 else "mid")
        w, l = errors(r)
        parts[key][0] += w * wt
        parts[key][1] += l * wt
    return {k: (100 * w / exact, 100 * l / exact) for k, (w, l) in parts.items()}


def by_cells(run, edges):
    """The error in bins of distance from the leading edge, in cells of the base grid."""
    rows, exact, weights, cells = load(run)
    bins = [[0.0, 0.0] for _ in range(len(edges) + 1)]
    for r, wt in zip(rows, weights):
        d = float(r["s"]) * cells
        k = next((j for j, e in enumerate(edges) if d < e), len(edges))
        w, l = errors(r)
        bins[k][0] += w * wt
        bins[k][1] += l * wt
    return cells, [(100 * w / exact, 100 * l / exact) for w, l in bins]


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if args else 2)
    global PREFIX
    if args[0] == "--mean":
        PREFIX = "mean_"
        args = args[1:]
    edges = None
    if args and args[0] == "--cells":
        try:
            edges = [float(e) for e in args[1].split(",")]
        except (IndexError, ValueError):
            sys.exit("plate_error_split: --cells takes increasing distances in cells, e.g. "
                     "--cells 12,24,48,96")
        if any(b <= a for a, b in zip(edges, edges[1:])) or edges[0] <= 0:
            sys.exit(f"plate_error_split: --cells {args[1]}: the distances must be positive "
                     "and increasing")
        args = args[2:]
        if not args:
            sys.exit("plate_error_split: no RUN_DIR after --cells")
    if not args:
        sys.exit("plate_error_split: no RUN_DIR given")
    for run in args:
        path = os.path.join(run, "faces.csv")
        if not os.path.exists(path):
            sys.exit(f"plate_error_split: {run} has no faces.csv (is it a plate_run --out "
                     "folder of a run that has ended?)")
        if PREFIX:
            with open(path) as f:
                first = next(csv.DictReader(f), {})
            if math.isnan(float(first.get("mean_p_windward", "nan") or "nan")):
                sys.exit(f"plate_error_split: --mean: {path} has no time means (run plate_run "
                         "with --average-from T)")
    if edges:
        names = [f"{a:g}-{b:g}" for a, b in zip([0.0] + edges, edges)] + [f"{edges[-1]:g}-end"]
        print("| run | cells | " + " | ".join(f"{b} cells (windward leeward)" for b in names) +
              " | total |")
        print("|---" * (len(names) + 3) + "|")
        for run in args:
            cells, b = by_cells(run, edges)
            parts = [f"{w + l:+.4f} ({w:+.4f} {l:+.4f})" for w, l in b]
            total = sum(w + l for w, l in b)
            print(f"| {os.path.basename(run.rstrip('/'))} | {cells} | " + " | ".join(parts) +
                  f" | {total:+.4f} |")
        return
    print("| run | leading-edge 5 % (windward + leeward) | middle 90 % | trailing-edge 5 % |")
    print("|---|---|---|---|")
    for run in args:
        p = split(run)
        cells = [f"{w + l:+.3f} ({w:+.3f} {l:+.3f})" for w, l in (p["le"], p["mid"], p["te"])]
        print(f"| {os.path.basename(run.rstrip('/'))} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
