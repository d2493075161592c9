#!/usr/bin/env python3
"""The slow swing of a plate run's lift and plateaus, and their mean over whole periods.

Usage: scripts/plate_history.py [--from T0] [--to T1] [--exact LIFT] RUN_DIR [RUN_DIR ...]

Reads history.csv (t, lift, p_windward, p_leeward every check) and summary.csv of each
plate_run --out folder and prints, for t in [T0, T1] (default 4 to the end of the run): the range
of the lift and of the two plateaus, the lift at the last check, its time mean over [T0, T1] (the same times on every grid
make a grid study's errors comparable where the lift swings or settles late), the period of the
lift's swing (the mean spacing of its
upward crossings of its mean, with a hysteresis of a tenth of its half-range so that the 1e-5
flicker is not counted; none where the lift stays within 1e-5 of its mean) and the lift's mean over the whole periods between the first and the
last upward crossing, with its error in percent of the exact lift (docs/validation.md, "The slow
swing"). The exact lift is summary.csv's; a run without one (still going, or stopped) needs
--exact.
"""
import csv
import os
import sys


def load(run, exact):
    with open(os.path.join(run, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    path = os.path.join(run, "summary.csv")
    if os.path.exists(path):
        with open(path) as f:
            exact = float(next(csv.DictReader(f))["lift_exact"])
    elif exact is None:
        sys.exit(f"plate_history: {run} has no summary.csv (a run still going, or stopped): give "
                 "the exact lift with --exact, e.g. --exact 1.575875788 at 18 degrees, Mach 1.8")
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    return cols, exact


def trapezoid_mean(t, v, a, b):
    """Mean of the piecewise linear v(t) over the samples with a <= t <= b."""
    pts = [(x, y) for x, y in zip(t, v) if a - 1e-9 <= x <= b + 1e-9]
    area = sum(0.5 * (y0 + y1) * (x1 - x0) for (x0, y0), (x1, y1) in zip(pts, pts[1:]))
    return area / (pts[-1][0] - pts[0][0])


def upward_crossings(t, v, level, band):
    """Times where v rises through `level`, counted only after it has been below level - band."""
    out, armed = [], False
    for (t0, v0), (t1, v1) in zip(zip(t, v), zip(t[1:], v[1:])):
        if v0 < level - band:
            armed = True
        if armed and v0 < level <= v1:
            out.append(t0 + (t1 - t0) * (level - v0) / (v1 - v0))
            armed = False
    return out


def analyse(run, t0, t1, exact):
    cols, exact = load(run, exact)
    t = cols["t"]
    t1 = t[-1] if t1 is None else t1
    sel = [i for i, x in enumerate(t) if t0 <= x <= t1]
    if len(sel) < 3:
        sys.exit(f"plate_history: {run}: fewer than 3 checks in t = [{t0}, {t1}] "
                 f"(the run reaches t = {t[-1]}); give a smaller --from")
    ts = [t[i] for i in sel]
    lift = [cols["lift"][i] for i in sel]
    mean = trapezoid_mean(ts, lift, ts[0], ts[-1])
    half = 0.5 * (max(lift) - min(lift))
    ups = upward_crossings(ts, lift, mean, 0.1 * half)
    res = {"run": os.path.basename(run.rstrip("/")), "t": (ts[0], ts[-1]),
           "lift": (min(lift), max(lift)), "exact": exact, "last": lift[-1], "time_mean": mean}
    for k in ("p_windward", "p_leeward"):
        if k in cols:
            v = [cols[k][i] for i in sel]
            res[k] = (min(v), max(v))
    if half < 1e-5 * abs(mean):  # steady: what crosses the mean is the limiter's flicker
        ups = []
    if len(ups) >= 2:
        res["period"] = (ups[-1] - ups[0]) / (len(ups) - 1)
        res["periods"] = len(ups) - 1
        res["mean"] = trapezoid_mean(t, cols["lift"], ups[0], ups[-1])
        res["window"] = (ups[0], ups[-1])
    return res


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if args else 2)
    t0, t1, exact, runs = 4.0, None, None, []
    while args:
        a = args.pop(0)
        if a in ("--from", "--to", "--exact"):
            if not args:
                sys.exit(f"plate_history: {a} needs a number, e.g. {a} 4")
            v = float(args.pop(0))
            if a == "--exact":
                exact = v
            else:
                t0, t1 = (v, t1) if a == "--from" else (t0, v)
        else:
            runs.append(a)
    print("| run | t | lift at the last t (error %) | lift range (error %) | p_windward range | "
          "p_leeward range | time mean (error %) | period | whole periods | mean lift | error % |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for run in runs:
        r = analyse(run, t0, t1, exact)
        e = lambda v: 100 * (v - r["exact"]) / abs(r["exact"])  # noqa: E731
        lo, hi = r["lift"]
        pw = "%.4f-%.4f" % r["p_windward"] if "p_windward" in r else "-"
        pl = "%.4f-%.4f" % r["p_leeward"] if "p_leeward" in r else "-"
        if "mean" in r:
            tail = (f"{r['period']:.2f} | {r['periods']} ({r['window'][0]:.2f}-"
                    f"{r['window'][1]:.2f}) | {r['mean']:.5f} | {e(r['mean']):+.3f}")
        else:
            tail = "- | none (steady to 1e-5, or fewer than two crossings) | - | -"
        print(f"| {r['run']} | {r['t'][0]:.2f}-{r['t'][1]:.2f} | {r['last']:.5f} "
              f"({e(r['last']):+.3f}) | {lo:.5f}-{hi:.5f} "
              f"({e(lo):+.3f} {e(hi):+.3f}) | {pw} | {pl} | {r['time_mean']:.6f} "
              f"({e(r['time_mean']):+.4f}) | {tail} |")


if __name__ == "__main__":
    main()
