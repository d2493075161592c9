#!/usr/bin/env python3
"""The free rigid piston in a channel of air (cases/free_piston.textproto) through the real
services: explicit and implicit coupling against the linear-acoustic decay of its velocity.

While no reflected wave has come back, each face of the piston sees the pressure of a simple
wave, p = p0 +- rho c v, so m dv/dt = -2 rho c v: v = v0 exp(-t / tau), tau = m / (2 rho c), and
the travel x = v0 tau (1 - exp(-t / tau)). The nonlinear error is O(v0 / c) (0.3 % at v0 = 1 m/s).
The mass ratio mu = m / (rho c dt) sets the added-mass effect: the explicit staggered step
multiplies v by 1 - 2 / mu (unstable below mu = 1).

For each mass ratio and scheme it prints the error in the velocity, max_n |v_n - v(t_n)| / v0
(v_n from the piston's positions: the rigid structure moves it by dt (v_n + v_n+1) / 2), the
error in the travel at the end, |x_N - x(t_N)| / x(t_N), and the coupling iterations per step.

  scripts/free_piston.py [--mass-ratios 100,10,...] [--schemes explicit,aitken,iqn-ils]
                         [--end-time T] [--nx N] [--check MU:TOL]
--check MU:TOL runs the one mass ratio MU and exits 1 unless every IQN-ILS step converged with
a velocity error below TOL while the explicit scheme's exceeds 10 TOL (it diverges), and the
IQN-ILS error at the same mass on twice the cells is below 0.7 times it (the error left is the
fluid's, first order in the cell size).
THINFSI_BUILD_DIR: the build (default build/); the run folders go under ${TMPDIR:-/tmp}.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "free_piston.textproto")
RHO, P0, GAMMA, V0 = 1.2, 1.0e5, 1.4, 1.0  # as in the case file
C = math.sqrt(GAMMA * P0 / RHO)


NX = 200  # the case's grid: nx x nx / 50 cells on 1 m x 0.02 m (--nx)


def run(out, mass, scheme, end_time):
    sets = [f"structure.rigid.mass_per_length={mass!r}", f"end_time={end_time!r}",
            f"grid.nx={NX}", f"grid.ny={NX // 50}"]
    if scheme != "explicit":
        sets += ["coupling.scheme=implicit", f"coupling.acceleration={scheme}",
                 "coupling.max_iterations=100"]
        if scheme == "iqn-ils":
            sets += ["coupling.reuse_steps=8"]
    cmd = ["bash", os.path.join(ROOT, "deploy", "launch.sh"), CASE, "--out", out, "--overwrite",
           "--threads", "1", "--no-plots", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    with open(out + ".log", "w") as log:
        status = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    rows = []
    if os.path.exists(os.path.join(out, "history.csv")):
        rows = [r for r in csv.DictReader(open(os.path.join(out, "history.csv")))
                if r["phase"] == "coupled"]
    return status, rows


def errors(rows, mass):
    """(velocity error, travel error, finite) against the acoustic decay."""
    tau = mass / (2 * RHO * C)
    v, x_prev, t_prev, ev = V0, 0.0, 0.0, 0.0
    for r in rows:
        t, x = float(r["time"]), float(r["deflection_x"])
        v = 2 * (x - x_prev) / (t - t_prev) - v
        if not math.isfinite(v):
            return math.inf, math.inf
        ev = max(ev, abs(v - V0 * math.exp(-t / tau)) / V0)
        x_prev, t_prev = x, t
    x_exact = V0 * tau * (1 - math.exp(-t_prev / tau))
    return ev, abs(x_prev - x_exact) / x_exact


def fluid_dt(work, end_time):
    """The coupled step the CFL condition gives (the piston at 1 m/s does not limit it)."""
    status, rows = run(os.path.join(work, "dt"), 1.0, "explicit", end_time / 50)
    if status != 0 or not rows:
        sys.exit(f"free_piston.py: the probe run failed (status {status}); see {work}/dt.log")
    return float(rows[0]["dt"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mass-ratios", default="100,10,3,2,1,0.5,0.2,0.1")
    ap.add_argument("--schemes", default="explicit,aitken,iqn-ils")
    ap.add_argument("--end-time", type=float, default=1.0e-3, help="s; before 1.46e-3 (echoes)")
    ap.add_argument("--nx", type=int, default=200, help="cells along the channel (a multiple of 50)")
    ap.add_argument("--check", default="", help="MU:TOL (see the header)")
    ap.add_argument("--keep", action="store_true", help="keep the run folders")
    a = ap.parse_args()
    try:
        ratios = [float(m) for m in a.mass_ratios.split(",")]
        check = [float(v) for v in a.check.split(":")] if a.check else None
        if check is not None and len(check) != 2:
            raise ValueError(a.check)
    except ValueError as e:
        print(f"free_piston.py: not a number in {e}; give --mass-ratios 100,10 and --check MU:TOL",
              file=sys.stderr)
        return 2
    schemes = a.schemes.split(",")
    if a.nx < 50 or a.nx % 50:
        print(f"free_piston.py: --nx {a.nx}: give a multiple of 50 (the channel is 50 cells long "
              "per cell across)", file=sys.stderr)
        return 2
    global NX
    NX = a.nx
    if check:
        ratios, schemes = [check[0]], ["explicit", "iqn-ils"]
    work = tempfile.mkdtemp(prefix=f"thinfsi-free-piston-{os.getpid()}-")
    dt = fluid_dt(work, a.end_time)
    print(f"rho c = {RHO * C:.4g} kg/(m^2 s), dt = {dt:.4g} s, rho c dt = {RHO * C * dt:.4g} kg/m^2,"
          f" t_end = {a.end_time:.3g} s")
    print(f"{'mu':>6} {'m kg/m^2':>10} {'scheme':>9} {'steps':>6} {'err_v':>10} {'err_x':>10}"
          f" {'mean_it':>8} {'max_it':>7}")
    result = {}
    for mu in ratios:
        mass = mu * RHO * C * dt
        for scheme in schemes:
            out = os.path.join(work, f"mu{mu:g}-{scheme}")
            status, rows = run(out, mass, scheme, a.end_time)
            ev, ex = errors(rows, mass) if rows else (math.inf, math.inf)
            it = "-"
            if status == 0:
                s = json.load(open(os.path.join(out, "summary.json")))
                it = (f"{s.get('mean_coupling_iterations', 1):8.3g} "
                      f"{s.get('max_coupling_iterations', 1):7}")
            else:
                it = f"failed (status {status}) at step {len(rows)}"
                ev = ex = math.inf
            result[scheme] = (status, ev, ex)
            print(f"{mu:6g} {mass:10.4g} {scheme:>9} {len(rows):6} {ev:10.3g} {ex:10.3g} {it}",
                  flush=True)
    if check:
        tol = check[1]
        status, ev, _ = result["iqn-ils"]
        _, eve, _ = result["explicit"]
        s = json.load(open(os.path.join(work, f"mu{check[0]:g}-iqn-ils", "summary.json")))
        NX = 2 * a.nx
        fine = os.path.join(work, "fine-iqn-ils")
        fine_status, rows = run(fine, check[0] * RHO * C * dt, "iqn-ils", a.end_time)
        ev_fine = errors(rows, check[0] * RHO * C * dt)[0] if fine_status == 0 else math.inf
        if fine_status != 0:
            with open(fine + ".log") as log:
                tail = log.readlines()[-15:]
            print(f"the run on {2 * a.nx} cells failed (status {fine_status}); the end of "
                  f"{fine}.log:\n" + "".join(tail), end="")
        print(f"mu = {check[0]:g} on {2 * a.nx} cells, iqn-ils: err_v {ev_fine:.3g}")
        checks = {f"iqn-ils converged every step": status == 0 and s["unconverged_steps"] == 0,
                  f"iqn-ils velocity error below {tol:g}": ev < tol,
                  f"explicit error above {10 * tol:g}": eve > 10 * tol,
                  "iqn-ils error on twice the cells below 0.7 times": ev_fine < 0.7 * ev}
        for what, ok in checks.items():
            print(f"check: {what}: {'yes' if ok else 'NO'}")
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
        return 0 if all(checks.values()) else 1
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
