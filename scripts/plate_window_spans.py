#!/usr/bin/env python3
"""The plate's lift with the tip treatment refitted over other spans (docs/validation.md, "The
windward shock's limit cycle, and the rate from long time means").

Usage: scripts/plate_window_spans.py [--mean] [--split P] RUN_DIR [RUN_DIR ...]

Reads faces.csv and summary.csv of plate_run --out folders of uniform runs (no --refine-levels)
and redoes the tip treatment of GhostFluid::load_pressures offline: within the window a = W h of
each tip (W cells, at most L / 4, L the rod's length) each face takes the fit through five points
equally spaced over [a, K a], its samples interpolated linearly there: a line (degree 1, the
code's with K = 2), a constant (degree 0) or a parabola (degree 2). It prints the signed lift
error of each run (percent of the exact lift) and the rates between successive runs ("-": the
error changes sign or grows; "*": the span passes the middle of the rod), in two tables:
  - windows that grow by G cells per halving of h, W = 12 + G log2(n / 50) with n = L / h, for
    each degree 0 and 1, span K and growth G (the code's law until 2026-12-18: a line, K = 2,
    G = 4);
  - windows that grow as a power of the cells, W = 12 max(1, n / 50)^P, a line or a parabola
    with K = 2 (the code's law from 2026-12-18: a line, P = 1/2).
The code's own law reproduces the runs' lifts (the treatment acts on the loads only, so a refit
of a run made with another law is the run with this one).

--mean: the time-mean samples (mean_sample_*, plate_run --average-from T) instead of those at
the run's last time.

--split P: instead of the tables, the error of the line over [a, 2 a] with the window
W = 12 max(1, n / 50)^P (P = 0: the law before, 12 + 4 log2(n / 50)) split by distance from the
nearer tip in cells, in the bins 0-12, 12-24, 24-48, 48-96 and 96 on, windward / leeward.
"""
import csv
import math
import os
import sys

FIT_POINTS = 5


def load(run, prefix):
    faces, summary = os.path.join(run, "faces.csv"), os.path.join(run, "summary.csv")
    if not (os.path.exists(faces) and os.path.exists(summary)):
        sys.exit(f"plate_window_spans: {run} lacks faces.csv or summary.csv (a plate_run --out "
                 "folder of a run that has ended?)")
    with open(faces) as f:
        rows = list(csv.DictReader(f))
    with open(summary) as f:
        info = next(csv.DictReader(f))
    if any(int(r.get("level", "0") or 0) > 0 for r in rows):
        sys.exit(f"plate_window_spans: {run} is a refined run; give uniform runs")
    if prefix and math.isnan(float(rows[0].get("mean_sample_windward", "nan") or "nan")):
        sys.exit(f"plate_window_spans: --mean: {faces} has no time means (run plate_run with "
                 "--average-from T)")
    s = [float(r["s"]) for r in rows]
    pw = [float(r[prefix + "sample_windward"]) for r in rows]
    pl = [float(r[prefix + "sample_leeward"]) for r in rows]
    nx, ny = float(info["nx"]), float(info["ny"])
    h = max(1.7 / nx, 1.0 / ny)
    length = 1.0 / math.cos(math.radians(float(info["alpha"])))
    exact = (float(rows[0]["p_windward_exact"]), float(rows[0]["p_leeward_exact"]))
    return s, pw, pl, h, length, exact


def interp(s, p, x):
    """p at the fraction x of the rod, linear between the samples."""
    if x <= s[0]:
        return p[0]
    for i in range(len(s) - 1):
        if x <= s[i + 1]:
            t = (x - s[i]) / (s[i + 1] - s[i])
            return p[i] * (1 - t) + p[i + 1] * t
    return p[-1]


def fit(s, p, a, span, degree, from_first):
    """The fit through FIT_POINTS samples over [a, span a] from one tip (fractions of the rod)."""
    r = [a * (1 + (span - 1) * k / (FIT_POINTS - 1)) for k in range(FIT_POINTS)]
    q = [interp(s, p, x if from_first else 1 - x) for x in r]
    rm, qm = sum(r) / FIT_POINTS, sum(q) / FIT_POINTS
    if degree == 0:
        return lambda d: qm
    if degree == 2:
        return parabola(r, q)
    slope = sum((x - rm) * (y - qm) for x, y in zip(r, q)) / sum((x - rm) ** 2 for x in r)
    return lambda d: qm + slope * (d - rm)


def solve(m, b):
    """The solution of the small linear system m x = b (Gaussian elimination, partial pivoting)."""
    n = len(b)
    a = [row[:] + [v] for row, v in zip(m, b)]
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(a[i][c]))
        a[c], a[p] = a[p], a[c]
        for i in range(c + 1, n):
            f = a[i][c] / a[c][c]
            a[i] = [x - f * y for x, y in zip(a[i], a[c])]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (a[i][n] - sum(a[i][j] * x[j] for j in range(i + 1, n))) / a[i][i]
    return x


def parabola(r, q):
    """The least-squares parabola through the points (r, q), as a function."""
    rm = sum(r) / len(r)
    t = [(x - rm) / rm for x in r]  # centred and scaled: a well-conditioned system
    m = [[sum(x ** (i + j) for x in t) for j in range(3)] for i in range(3)]
    c = solve(m, [sum(y * x ** i for x, y in zip(t, q)) for i in range(3)])
    return lambda d: c[0] + c[1] * (d - rm) / rm + c[2] * ((d - rm) / rm) ** 2


BINS = (0, 12, 24, 48, 96)  # cells from the nearer tip, for --split


def log_window(growth):
    """W = 12 + growth log2(n / 50) cells on a rod of n cells (the code's law until 2026-12-18
    with growth 4)."""
    return lambda n: 12 + growth * max(0.0, math.log2(n / 50))


def power_window(power):
    """W = 12 max(1, n / 50)^power cells on a rod of n cells (the code's law with power 1/2)."""
    return lambda n: 12 * max(1.0, n / 50) ** power


def contributions(run, prefix, window, span, degree):
    """Each sample's share of the signed lift error (%) as (face, cells from the nearer tip,
    share), the window as a fraction of the rod, and the rod's length in cells; window(n) is the
    window in cells on a rod of n cells."""
    s, pw, pl, h, length, (ew, el) = load(run, prefix)
    n = length / h
    a = min(window(n) * h, 0.25 * length) / length  # the window as a fraction of the rod
    out = []
    for p, e, sign, face in ((pw, ew, 1, "windward"), (pl, el, -1, "leeward")):
        first, last = fit(s, p, a, span, degree, True), fit(s, p, a, span, degree, False)
        for x, q in zip(s, p):
            v = first(x) if x < a else (last(1 - x) if x > 1 - a else q)
            out.append((face, min(x, 1 - x) * n, 100 * sign * (v - e) / len(s) / (ew - el)))
    return out, a, n


def lift_error(run, prefix, window, span, degree):
    """The signed lift error (%), and whether the fit's span passes the rod's middle."""
    out, a, _ = contributions(run, prefix, window, span, degree)
    return sum(c for _, _, c in out), span * a > 0.5


def split(runs, prefix, power):
    """The --split table."""
    window = power_window(power) if power > 0 else log_window(4)
    edges = list(BINS) + [math.inf]
    names = [f"{a}-{b}" if b < math.inf else f"{a} on" for a, b in zip(edges, edges[1:])]
    print(f"| run | window (cells) | {' | '.join(names)} | total |")
    print("|---" * (len(names) + 3) + "|")
    for r in runs:
        out, a, n = contributions(r, prefix, window, 2, 1)
        cells = []
        for lo, hi in zip(edges, edges[1:]):
            part = {f: sum(c for g, d, c in out if g == f and lo <= d < hi)
                    for f in ("windward", "leeward")}
            cells.append(f"{part['windward']:+.4f} / {part['leeward']:+.4f}")
        print(f"| {os.path.basename(r.rstrip('/'))} | {a * n:.1f} | " + " | ".join(cells) +
              f" | {sum(c for _, _, c in out):+.4f} |")
    print("(windward / leeward, signed % of the exact lift, by cells from the nearer tip)")


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        sys.exit(0 if args else 2)
    prefix, power = "", None
    while args and args[0] in ("--mean", "--split"):
        if args[0] == "--mean":
            prefix, args = "mean_", args[1:]
            continue
        try:
            power = float(args[1])
        except (IndexError, ValueError):
            sys.exit("plate_window_spans: --split needs the window's power P (0: the law before)")
        if not power >= 0:
            sys.exit(f"plate_window_spans: --split {args[1]}: P must be 0 or more")
        args = args[2:]
    if not args:
        sys.exit("plate_window_spans: no RUN_DIR given")
    for r in args:
        load(r, prefix)  # every folder checked before the table starts
    if power is not None:
        split(args, prefix, power)
        return
    names = " | ".join(os.path.basename(r.rstrip("/")) for r in args)

    def row(label, window, span, degree):
        res = [lift_error(r, prefix, window, span, degree) for r in args]
        e = [x for x, _ in res]
        rates = [f"{math.log2(a / b):.2f}" if a * b > 0 and abs(b) < abs(a) else "-"
                 for a, b in zip(e, e[1:])]
        print(f"| {('constant', 'line', 'parabola')[degree]} | {label} | " +
              " | ".join(f"{x:+.4f}{' *' if far else ''}" for x, far in res) +
              f" | {', '.join(rates)} |")

    print(f"| fit | span K, growth G | {names} | rates |")
    print("|---" * (len(args) + 3) + "|")
    for degree in (1, 0):
        for span in (2, 3, 4, 6):
            for growth in (4, 8):
                row(f"{span}, {growth}", log_window(growth), span, degree)
    print()
    print(f"| fit | W = 12 (n / 50)^P, P | {names} | rates |")
    print("|---" * (len(args) + 3) + "|")
    for degree in (1, 2):
        for power, label in ((1 / 3, "1/3"), (0.4, "2/5"), (0.5, "1/2"), (2 / 3, "2/3")):
            row(label, power_window(power), 2, degree)
    print("(*: the fit's span passes the middle of the rod, into the other tip's half)")


if __name__ == "__main__":
    main()
