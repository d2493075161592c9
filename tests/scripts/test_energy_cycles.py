#!/usr/bin/python3
"""scripts/energy_cycles.py on a made-up history whose budget is known exactly.

The middle's deflection is 0.3 - 0.1 cos(2 pi t / T): minima at t = k T. Over the run the flow's
work grows by 50 J/m a period and the mechanical energy (kinetic + strain) by 20 J/m a period, so
every whole cycle must read flow work 50, mech change 20, dissipated 30. A history without coupled
steps, a rod that does not move and a missing file must each be refused with exit status 2.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "energy_cycles.py")
T = 6e-3  # s
COLUMNS = ["phase", "step", "time", "deflection_x", "kinetic", "strain", "external_work"]


def write(folder, rows):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "history.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(rows)


def run(folder):
    return subprocess.run([sys.executable, SCRIPT, folder], capture_output=True, text=True)


def main():
    tmp = tempfile.mkdtemp(prefix="thinfsi_energy_cycles_")
    dt, n = 1e-5, 3100  # 31 ms: cut at 6, 12, 18, 24, 30 ms (the first minimum after 4 ms)
    rows = [["held", 0, 0.0, 0.0, 0.0, 0.0, 0.0]]
    for k in range(1, n + 1):
        t = k * dt
        ke = 1000 + 500 * math.sin(2 * math.pi * t / T) ** 2 + 20 * t / T
        rows.append(["coupled", k, t, 0.3 - 0.1 * math.cos(2 * math.pi * t / T), ke - 300, 300,
                     50 * t / T])
    good = os.path.join(tmp, "good")
    write(good, rows)
    out = run(good)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()[1:]
    assert len(lines) == 4, out.stdout
    for line in lines:
        cells = line.split()
        start, work, mech, lost = float(cells[0]), float(cells[3]), float(cells[4]), float(cells[5])
        assert abs(start / 6.0 - round(start / 6.0)) < 1e-6, line
        assert abs(work - 50) < 0.05 and abs(mech - 20) < 0.05 and abs(lost - 30) < 0.05, line
        assert float(cells[7]) == 0.2 and float(cells[9]) == 0.4, line  # deflection range

    still = os.path.join(tmp, "still")
    write(still, [["coupled", k, k * dt, 0.1, 0, 0, 0] for k in range(1, 200)])
    held = os.path.join(tmp, "held")
    write(held, rows[:1])
    for folder, says in ((still, "never changes"), (held, "no coupled steps"),
                         (os.path.join(tmp, "none"), "no ")):
        out = run(folder)
        assert out.returncode == 2 and says in out.stderr, (folder, out.returncode, out.stderr)
    print("energy_cycles: 4 cycles of 50 / 20 / 30 J/m read back; 3 bad inputs refused")


if __name__ == "__main__":
    main()
