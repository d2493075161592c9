#!/usr/bin/python3
"""The structure's energy budget cycle by cycle, from a coupled run's history.csv.

usage: energy_cycles.py RUN_DIR [--after T_MS] [--gap G_MS]

For a rod that oscillates about a mean shape (the flexible case's breathing, docs/validation.md
"The flexible structure"), splits the coupled phase at the minima of the middle's deflection
(`deflection_x`: the tips of that case are restrained in x) and prints, per cycle:
  flow work    the work the flow's pressures did on the rod over the cycle (`external_work`),
  mech change  the change of kinetic plus strain energy over it,
  dissipated   their difference: what the Newmark scheme took out (beta = 1/2, gamma = 1 takes,
               the trapezoidal rule gives 0 to round-off for a linear rod),
with the cycle's largest kinetic energy and its range of deflection. A cycle whose flow work is
positive while its mechanical energy stays put is one the flow feeds and only the scheme's
dissipation holds in check.
Minima are looked for after T_MS milliseconds after the release (default 4: past the first
swing), at least G_MS apart (default 2). J per metre of span, milliseconds of the coupled clock.
"""
import argparse
import csv
import os
import sys

COLUMNS = ("phase", "time", "deflection_x", "kinetic", "strain", "external_work")


def fail(message):
    print(f"energy_cycles: {message}", file=sys.stderr)
    sys.exit(2)


def read(run_dir):
    path = os.path.join(run_dir, "history.csv")
    if not os.path.isfile(path):
        fail(f"no {path}: give the output folder of a coupled run (docs/output.md)")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            fail(f"{path} has no column {', '.join(missing)}: not a coordinator's history")
        rows = []
        for line, r in enumerate(reader, start=2):
            if r["phase"] != "coupled":
                continue
            try:
                rows.append({c: float(r[c]) for c in COLUMNS[1:]})
            except ValueError:
                fail(f"{path}, line {line}: a value that is not a number")
    if not rows:
        fail(f"{path} has no coupled steps")
    return rows


def minima(rows, after, gap, half_width=40):
    """Indices of the deflection's local minima (over +-half_width steps) after `after` s."""
    d = [r["deflection_x"] for r in rows]
    found = []
    for i in range(half_width, len(rows) - half_width):
        window = d[i - half_width : i + half_width + 1]
        # a true minimum: the lowest of its window and below both of the window's ends
        if rows[i]["time"] <= after or d[i] != min(window) or d[i] >= min(window[0], window[-1]):
            continue
        if not found or rows[i]["time"] - rows[found[-1]]["time"] > gap:
            found.append(i)
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run_dir")
    p.add_argument("--after", type=float, default=4.0, help="ms after the release (default 4)")
    p.add_argument("--gap", type=float, default=2.0, help="least ms between minima (default 2)")
    a = p.parse_args()
    rows = read(a.run_dir)
    if max(r["deflection_x"] for r in rows) == min(r["deflection_x"] for r in rows):
        fail("the middle's deflection never changes in the coupled phase: nothing oscillates")
    cuts = minima(rows, a.after * 1e-3, a.gap * 1e-3)
    if len(cuts) < 2:
        fail(f"fewer than two deflection minima after {a.after} ms: no whole cycle to budget")
    print("   cycle (ms)      flow work  mech change  dissipated   KE max   deflection (m)")
    for i, j in zip(cuts, cuts[1:]):
        r0, r1 = rows[i], rows[j]
        work = r1["external_work"] - r0["external_work"]
        mech = (r1["kinetic"] + r1["strain"]) - (r0["kinetic"] + r0["strain"])
        span = rows[i : j + 1]
        print(
            f"{r0['time'] * 1e3:7.2f} - {r1['time'] * 1e3:6.2f}  {work:10.1f}  {mech:11.1f}"
            f"  {work - mech:10.1f}  {max(r['kinetic'] for r in span):7.0f}"
            f"   {min(r['deflection_x'] for r in span):.3f} ... {max(r['deflection_x'] for r in span):.3f}"
        )


if __name__ == "__main__":
    main()
