#!/usr/bin/python3
"""scripts/plate_window_spans.py on made-up plate runs whose refitted lift is known exactly.

Each run is a 15-degree plate on N x M cells (two samples a cell, as plate_run writes them) with
exact plateaus 2 and 0.5. Its samples are:
  - a bump on the leeward face, +B over the first D cells from each tip and exact beyond: a
    window of more than D cells (its line fitted over [a, 2 a], where the samples are exact)
    removes it, so the lift is exact; a window of less takes the bump's rest beyond it as it is;
  - or a constant excess E on the whole leeward face: every law keeps it, -E / 1.5 of the lift.
The --split rows must add up to the table's total, and bad input must stop with status 2 or 1 and
a message naming what is wrong.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "plate_window_spans.py")
PW, PL = 2.0, 0.5  # the exact plateaus


def write(folder, nx, ny, leeward_excess):
    """A run folder whose leeward samples are PL + leeward_excess(cells from the nearer tip)."""
    os.makedirs(folder, exist_ok=True)
    h = max(1.7 / nx, 1.0 / ny)
    cells = 1 / math.cos(math.radians(15)) / h
    n = 2 * math.ceil(cells)
    with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["nx", "ny", "alpha"])
        w.writerow([nx, ny, 15])
    with open(os.path.join(folder, "faces.csv"), "w", newline="") as f:
        w = csv.writer(f)
        cols = ["s", "p_windward_exact", "p_leeward_exact", "sample_windward", "sample_leeward"]
        w.writerow(cols + ["mean_" + c for c in cols[3:]])
        for k in range(n):
            s = (k + 0.5) / n
            pl = PL + leeward_excess(min(s, 1 - s) * cells)
            w.writerow([s, PW, PL, PW, pl, PW, pl])


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def rows_of(out, fit, label):
    """The errors of the row `| fit | label | ...` of the script's tables."""
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) > 3 and cells[0] == fit and cells[1] == label:
            return [float(c.split()[0]) for c in cells[2:-1]]
    raise AssertionError(f"no row {fit} | {label} in\n{out}")


def main():
    tmp = tempfile.mkdtemp(prefix="thinfsi_window_spans_")
    failures = []

    def check(what, ok):
        if not ok:
            failures.append(what)

    # A bump of +0.3 over the first 14 cells: windows of 17.3 and 24.4 cells (P = 1/2 on 170 x 100
    # and 340 x 200) remove it; a constant 12 cells (85 x 50, n = 52) does not.
    bump = lambda d: 0.3 if d < 14 else 0.0
    runs = []
    for nx, ny in ((85, 50), (170, 100), (340, 200)):
        runs.append(os.path.join(tmp, f"bump_{nx}"))
        write(runs[-1], nx, ny, bump)
    r = run("--mean", *runs)
    check(f"tables exit 0: {r.returncode} {r.stderr}", r.returncode == 0)
    e = rows_of(r.stdout, "line", "1/2")
    check(f"line 1/2 removes a bump inside its window on 170 and 340: {e}",
          abs(e[1]) < 1e-4 and abs(e[2]) < 1e-4)
    # on 85 x 50 the window is 12.2 cells: the bump's 12.2-14 cells stay, and the line through
    # [a, 2 a] (bump at its start) carries part of it into the window
    check(f"line 1/2 keeps part of a bump longer than its window on 85 x 50: {e}", e[0] < -0.5)
    # the old law (16.2 and 20.2 cells on 170 and 340) removes it too
    old = rows_of(r.stdout, "line", "2, 4")
    check(f"the law before removes it on 170 and 340: {old}",
          abs(old[1]) < 1e-4 and abs(old[2]) < 1e-4)

    # A constant leeward excess of 0.015: -1 % of the lift (1.5) with every law.
    flat = os.path.join(tmp, "flat_170")
    write(flat, 170, 100, lambda d: 0.015)
    r = run(flat)
    for fit, label in (("line", "2, 4"), ("constant", "3, 8"), ("line", "1/2"),
                       ("parabola", "2/3")):
        e = rows_of(r.stdout, fit, label)[0]
        check(f"a constant excess is kept by {fit} {label}: {e}", abs(e + 1.0) < 1e-3)

    # --split: the bins add up to the total, and the bump lies in 0-12 and 12-24 cells
    r = run("--mean", "--split", "0", runs[0])
    check(f"split exit 0: {r.returncode} {r.stderr}", r.returncode == 0)
    line = [l for l in r.stdout.splitlines() if l.startswith("| bump_85 ")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    parts = [sum(float(x) for x in c.split(" / ")) for c in cells[2:-1]]
    check(f"split parts add to the total: {parts} {cells[-1]}",
          abs(sum(parts) - float(cells[-1])) < 2e-4)
    check(f"split: nothing beyond 24 cells: {parts}", all(abs(p) < 1e-9 for p in parts[2:]))

    # bad input
    r = run("--split", "x", runs[0])
    check(f"--split x refused: {r.returncode} {r.stderr}", r.returncode != 0 and "--split" in r.stderr)
    r = run("--mean", os.path.join(tmp, "missing"))
    check(f"a missing folder refused: {r.returncode} {r.stderr}",
          r.returncode != 0 and "missing" in r.stderr)
    r = run()
    check(f"no arguments: usage, exit 2: {r.returncode}", r.returncode == 2)

    for f in failures:
        print("FAIL:", f)
    print("plate_window_spans:", "ok" if not failures else f"{len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
