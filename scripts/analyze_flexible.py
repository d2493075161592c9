#!/usr/bin/python3
"""Analysis of a finished run of the paper's flexible case (cases/flexible.textproto, docs/method.md 4.2).

usage: analyze_flexible.py RUN_DIR [--summary] [--no-frames] [--window x0,x1,y0,y1] [--no-gif]

Reads RUN_DIR/history.csv, RUN_DIR/out_NNNNN.structure.csv and .structure.h5 (the rod's nodes and
face pressures at each output) and RUN_DIR/fields_NNNNNN.h5 (docs/output.md), prints a report and
writes
  RUN_DIR/flexible_report.json          every number printed, with the series behind them
  RUN_DIR/plots/flexible_history.png    mid-point deflection, rod energies, shock on the centre line
  RUN_DIR/plots/flexible_t+T.png        pressure at the paper's times T (ms after the release,
                                        via scripts/plot_run.py), and flexible.gif over the whole run
With --summary (the launcher passes it) the headline figures also go into RUN_DIR/summary.json as
its "flexible" block (the file is rewritten atomically; nothing else in it changes).

Clocks: history.csv and the structure files carry the coupled clock (0 at the release); the
snapshots carry the fluid clock, which includes the held phase. Every time this script reports is
the coupled clock ("after release"), like the paper's; the hold time t_hold (the last held row of
history.csv) converts one into the other (fluid = t_hold + coupled).

Definitions (see docs/validation.md, "The flexible structure"):
  * held state: the snapshot at the release (fluid time = t_hold). Face pressures are sampled
    bilinearly at the rod's middle (its midpoint in y, at the rod's x) k = 1, 2, 3 cells upstream
    (windward) and downstream (leeward); k = 2 is the headline value. Face means: the same sampling
    at k = 2 over the central 80 % of the rod.
  * shock position on the centre line: scanning from the inflow, the first x where p rises above
    (p_inf + p_ns) / 2, p_ns the Rankine-Hugoniot pressure behind a normal shock at the free-stream
    Mach number, linearly interpolated between cells; stand-off = x of the rod's middle minus it.
  * deflection: x of the middle node minus the mean x of the two tips (the tips are restrained in
    x, so this equals the middle node's x minus its initial x, to round-off).
  * wave front: coming in from each tip, the rotation |theta| of the nodes falls below THETA_FRONT
    (0.1 rad) where the flexural wave has not yet arrived (the released rod first translates
    rigidly, theta = 0). The front is where |theta| first crosses THETA_FRONT going from the tip to
    the centre (linear between nodes); d_front is its distance along the reference rod from the
    middle, the larger of the two halves (the middle node has theta = 0 by symmetry, so d_front
    never reaches 0 exactly). The waves meet when the front enters the two middle elements:
    d_front falls to one element length (linear interpolation between the two outputs around it;
    that bracket is reported too). Beside it, the time of the middle's peak x-speed before the first
    maximum deflection (a parabola through the samples around it): the middle translates rigidly
    until the converging waves reach it, gets their kick, and the tension then brakes it.
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402

PROG = "analyze_flexible"
THETA_FRONT = 0.1  # rad: the rotation that marks the flexural wave front
PAPER = {  # docs/method.md 4.2 and the paper's section 5.2, times after the release
    "p_windward": 5.0, "p_leeward": 1.0, "t_meet_ms": 2.80, "t_max_deflection_ms": 3.60,
    "t_compression_at_shock_ms": 8.40, "t_settled_ms": 24.40, "dt_us": 8.0,
    "frames_ms": [1.20, 2.80, 3.60, 5.20, 6.80, 8.40, 24.40],
}


def die(msg):
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(2)


# ------------------------------------------------------------------------------------- inputs
def read_history(run):
    path = os.path.join(run, "history.csv")
    if not os.path.isfile(path):
        die(f"no {path}: the coordinator writes it; is {run} a finished coupled run?")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        die(f"{path} is empty")
    cols = {}
    for key in rows[0].keys():
        if key in ("phase", "limiter"):
            cols[key] = np.array([r[key] for r in rows])
        else:
            cols[key] = np.array([float(r[key]) if r[key] not in ("", None) else math.nan
                                  for r in rows])
    return cols


def read_structures(run):
    out = []
    for path in sorted(glob.glob(os.path.join(run, "out_[0-9][0-9][0-9][0-9][0-9].structure.csv"))):
        with open(path) as f:
            first = f.readline()
            header = [h.strip() for h in f.readline().split(",")]
            data = np.loadtxt(f, delimiter=",", ndmin=2)
        m = re.search(r"t\s*=\s*([-+0-9.eE]+)", first)
        ms = re.search(r"step\s+(\d+)", first)
        if "theta" not in header:
            die(f"{path}: no theta column: this script reads the rod service's output")
        out.append({"index": int(os.path.basename(path)[4:9]),
                    "t": float(m.group(1)) if m else math.nan,
                    "step": int(ms.group(1)) if ms else -1,
                    **{h: data[:, i] for i, h in enumerate(header)}})
    if not out:
        die(f"no out_NNNNN.structure.csv in {run}: the structure service writes one per output")
    return out


def snapshots(run):
    snaps = []
    for path in sorted(glob.glob(os.path.join(run, "fields_[0-9][0-9][0-9][0-9][0-9][0-9].h5"))):
        with h5py.File(path, "r") as f:
            snaps.append({"path": path, "index": int(os.path.basename(path)[7:13]),
                          "time": float(f.attrs["time"]), "step": int(f.attrs.get("step", -1))})
    if not snaps:
        die(f"no fields_NNNNNN.h5 in {run}")
    return snaps


def load_fields(path, names=("p", "rho", "u", "v")):
    with h5py.File(path, "r") as f:
        xf, yf = np.asarray(f["grid/x"]), np.asarray(f["grid/y"])
        return xf, yf, {n: np.asarray(f["fields/" + n], dtype=float) for n in names}


def bilinear(xc, yc, a, x, y):
    """a (ny, nx) at cell centres xc, yc, sampled at the point (x, y)."""
    i = np.clip(np.searchsorted(xc, x) - 1, 0, len(xc) - 2)
    j = np.clip(np.searchsorted(yc, y) - 1, 0, len(yc) - 2)
    sx = (x - xc[i]) / (xc[i + 1] - xc[i])
    sy = (y - yc[j]) / (yc[j + 1] - yc[j])
    return ((1 - sx) * (1 - sy) * a[j, i] + sx * (1 - sy) * a[j, i + 1]
            + (1 - sx) * sy * a[j + 1, i] + sx * sy * a[j + 1, i + 1])


def centre_line(xc, yc, p, y):
    """p along the row y (linear between the two rows around y)."""
    j = int(np.clip(np.searchsorted(yc, y) - 1, 0, len(yc) - 2))
    s = (y - yc[j]) / (yc[j + 1] - yc[j])
    return (1 - s) * p[j] + s * p[j + 1]


def shock_x(xc, line, threshold, x_stop):
    """First x (from the inflow) where line rises above threshold, upstream of x_stop."""
    for i in range(1, len(xc)):
        if xc[i] >= x_stop:
            break
        if line[i] > threshold >= line[i - 1]:
            return float(xc[i - 1] + (threshold - line[i - 1]) / (line[i] - line[i - 1])
                         * (xc[i] - xc[i - 1]))
    return math.nan


def first_local_max(t, v):
    """Time and value of the first local maximum of samples v(t), refined by a parabola."""
    for k in range(1, len(v) - 1):
        if v[k] >= v[k - 1] and v[k] > v[k + 1]:
            t0, t1, t2 = t[k - 1:k + 2]
            c = np.polyfit([t0 - t1, 0.0, t2 - t1], v[k - 1:k + 2], 2)
            if c[0] < 0:
                tm = -c[1] / (2 * c[0])
                return float(t1 + tm), float(np.polyval(c, tm)), float(t1), float(v[k])
            return float(t1), float(v[k]), float(t1), float(v[k])
    k = int(np.argmax(v))
    return float(t[k]), float(v[k]), float(t[k]), float(v[k])


def front_distance(theta, s_ref):
    """Distance from the middle (along the reference rod) of the flexural wave front: the larger of
    the two halves' fronts, each where |theta| first falls below THETA_FRONT coming in from the tip.
    0 when |theta| >= THETA_FRONT everywhere but at the middle node itself."""
    n = len(theta) - 1
    mid = s_ref[n // 2]
    ds = []
    for order in (range(0, n // 2 + 1), range(n, n // 2 - 1, -1)):
        idx = list(order)
        a = np.abs(theta[idx])
        d = 0.0
        for k in range(1, len(idx)):
            if a[k] < THETA_FRONT <= a[k - 1]:
                s0, s1 = s_ref[idx[k - 1]], s_ref[idx[k]]
                s = s0 + (a[k - 1] - THETA_FRONT) / (a[k - 1] - a[k]) * (s1 - s0)
                d = abs(mid - s)
                break
            if a[k] < THETA_FRONT and a[k - 1] < THETA_FRONT:  # no wave yet: front at the tip
                d = abs(mid - s_ref[idx[k - 1]])
                break
        ds.append(d)
    return max(ds)


def face_pressures(run, rods):
    """(t, mean windward, mean leeward) face pressure over the central 80 % of the rod at each
    output, from out_NNNNN.structure.h5 (p_plus: the + normal's side, which faces upstream)."""
    out = []
    for r in rods:
        path = os.path.join(run, f"out_{r['index']:05d}.structure.h5")
        if not os.path.isfile(path):
            continue
        with h5py.File(path, "r") as f:
            q = np.asarray(f["rod/quadrature_points"]).reshape(-1, 2)
            pp, pm = np.asarray(f["rod/p_plus"]), np.asarray(f["rod/p_minus"])
        # the central 80 %: the quadrature points run along the rod from node 0 to the last
        s = (np.arange(len(q)) + 0.5) / len(q)
        mid = np.abs(s - 0.5) <= 0.4
        if len(pp) == len(q) and np.any(pp[mid] != 0):  # the first output precedes any load
            out.append((r["t"], float(np.mean(pp[mid])), float(np.mean(pm[mid]))))
    return out


# ------------------------------------------------------------------------------------ analysis
def analyze(run, args):
    hist = read_history(run)
    rods = read_structures(run)
    snaps = snapshots(run)
    phase = hist["phase"]
    held, coupled = phase == "held", phase == "coupled"
    if not coupled.any():
        die(f"{run}/history.csv has no coupled step: the run did not reach the release")
    t_hold = float(hist["time"][held][-1]) if held.any() else 0.0
    rep = {"run": os.path.abspath(run), "paper": PAPER, "t_hold_s": t_hold,
           "held_steps": int(held.sum()), "coupled_steps": int(coupled.sum())}
    summ = os.path.join(run, "summary.json")
    if os.path.isfile(summ):
        with open(summ) as f:
            s = json.load(f)
        rep["wall_seconds"] = s.get("wall_seconds")
        rep["summary_held_steps"], rep["summary_steps"] = s.get("held_steps"), s.get("steps")
        rep["ended_by"] = s.get("ended_by")
    dt_c = hist["dt"][coupled]
    rep["coupled_dt_us"] = {"mean": 1e6 * float(np.mean(dt_c)), "min": 1e6 * float(dt_c.min()),
                            "max": 1e6 * float(dt_c.max())}
    lim, cnt = np.unique(hist["limiter"][coupled], return_counts=True)
    rep["coupled_limiters"] = {str(k): int(v) for k, v in zip(lim, cnt)}
    if held.any():
        rep["held_final_residual"] = float(hist["residual"][held][-1])

    # ---------------------------------------------------------------- 1. held steady state
    r0 = rods[0]
    n = len(r0["x"]) - 1
    mid = n // 2
    s_ref = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r0["x"]), np.diff(r0["y"])))])
    length = float(s_ref[-1])
    x_rod, y_mid = float(r0["x"][mid]), float(r0["y"][mid])
    snap0 = min(snaps, key=lambda s: abs(s["time"] - t_hold))
    xf, yf, F = load_fields(snap0["path"])
    xc, yc = 0.5 * (xf[1:] + xf[:-1]), 0.5 * (yf[1:] + yf[:-1])
    h = float(min(np.diff(xf).min(), np.diff(yf).min()))
    p_inf = float(np.median(F["p"][:, 0]))
    rho_inf, u_inf = float(np.median(F["rho"][:, 0])), float(np.median(F["u"][:, 0]))
    gamma = 1.4
    with h5py.File(snap0["path"], "r") as f:
        gamma = float(f.attrs.get("gamma", 1.4))
    mach = u_inf / math.sqrt(gamma * p_inf / rho_inf)
    p_ns = 1 + 2 * gamma / (gamma + 1) * (mach ** 2 - 1)  # behind a normal shock
    p_pitot = ((gamma + 1) ** 2 * mach ** 2 / (4 * gamma * mach ** 2 - 2 * (gamma - 1))) ** (
        gamma / (gamma - 1)) * (1 - gamma + 2 * gamma * mach ** 2) / (gamma + 1)
    pn = F["p"] / p_inf
    faces = {}
    for k in (1, 2, 3):
        faces[f"{k}_cells"] = {"windward": float(bilinear(xc, yc, pn, x_rod - k * h, y_mid)),
                               "leeward": float(bilinear(xc, yc, pn, x_rod + k * h, y_mid))}
    ys = np.linspace(r0["y"][0], r0["y"][-1], 201)
    ys = ys[np.abs(ys - y_mid) <= 0.4 * length]
    mean_w = float(np.mean([bilinear(xc, yc, pn, x_rod - 2 * h, y) for y in ys]))
    mean_l = float(np.mean([bilinear(xc, yc, pn, x_rod + 2 * h, y) for y in ys]))
    threshold = 0.5 * (1 + p_ns)
    line = centre_line(xc, yc, pn, y_mid)
    xs0 = shock_x(xc, line, threshold, x_rod)
    upstream = (xc > xs0 + 2 * h) & (xc < x_rod - h) if math.isfinite(xs0) else xc < 0
    rep["held"] = {
        "snapshot": os.path.basename(snap0["path"]), "fluid_time_s": snap0["time"],
        "p_inf_Pa": p_inf, "mach": mach, "h_m": h,
        "normal_shock_p_ratio": p_ns, "pitot_p_ratio": p_pitot,
        "middle_face_p_over_p_inf": faces,
        "windward": faces["2_cells"]["windward"], "leeward": faces["2_cells"]["leeward"],
        "windward_mean_central_80pc": mean_w, "leeward_mean_central_80pc": mean_l,
        "shock_threshold_p_over_p_inf": threshold,
        "shock_x_m": xs0, "standoff_m": x_rod - xs0, "standoff_over_length": (x_rod - xs0) / length,
        "p_just_behind_shock": float(line[upstream][0]) if upstream.any() else math.nan,
        "p_max_centre_line": float(line[xc < x_rod].max()),
    }

    # ---------------------------------------------------------------- rod histories
    t = np.array([r["t"] for r in rods])
    xtips = np.array([0.5 * (r["x"][0] + r["x"][-1]) for r in rods])
    xmid = np.array([r["x"][mid] for r in rods])
    defl = xmid - xtips
    defl0 = xmid - xmid[0]
    vxmid = np.array([r["vx"][mid] for r in rods])
    dfront = np.array([front_distance(r["theta"], s_ref) for r in rods])
    dt_out = float(np.median(np.diff(t))) if len(t) > 1 else math.nan
    rep["output_interval_ms"] = 1e3 * dt_out

    # ---------------------------------------------------------------- 2. waves meet
    meet = {"definition": f"flexural wave front = where |theta| crosses {THETA_FRONT} rad coming "
                          "in from a tip, d = its distance from the middle along the rod; meet = d "
                          "falls to one element length (linear between outputs)",
            "front_distance_m": [[1e3 * float(a), float(b)] for a, b in zip(t, dfront)]}
    le = length / n
    k0 = next((k for k in range(1, len(t)) if dfront[k] <= le), None)
    if k0 is not None:
        ta, tb, da, db = t[k0 - 1], t[k0], dfront[k0 - 1], dfront[k0]
        t_meet = ta + (da - le) / (da - db) * (tb - ta)
        meet.update({"t_ms": 1e3 * float(t_meet), "bracket_ms": [1e3 * float(ta), 1e3 * float(tb)],
                     "step_at_bracket_end": int(rods[k0]["step"]), "element_m": le})
        if k0 >= 2:
            meet["front_speed_before_meet_m_per_s"] = float(
                (dfront[k0 - 2] - da) / (t[k0 - 1] - t[k0 - 2]))
    else:
        meet["t_ms"] = math.nan
    # the middle accelerates as a rigid body until the converging waves reach it; their arrival
    # gives it a last kick and the tension then brakes it: its peak speed before the first maximum
    # deflection marks the same event
    kd = int(np.argmax(defl[: next((k for k in range(1, len(defl)) if defl[k] < defl[k - 1]),
                                   len(defl))]))
    kv = int(np.argmax(vxmid[: kd + 1]))
    if 0 < kv < len(t) - 1:
        c_ = np.polyfit(t[kv - 1:kv + 2] - t[kv], vxmid[kv - 1:kv + 2], 2)
        tv = t[kv] + (-c_[1] / (2 * c_[0]) if c_[0] < 0 else 0.0)
        tv = float(np.clip(tv, t[kv - 1], t[kv + 1]))
        vv = float(np.polyval(c_, tv - t[kv]))
    else:
        tv, vv = float(t[kv]), float(vxmid[kv])
    meet["t_centre_speed_max_ms"] = 1e3 * tv
    meet["centre_speed_max_m_per_s"] = vv
    rep["waves_meet"] = meet

    # ---------------------------------------------------------------- 3. max deflection
    tm, dm, tms, dms = first_local_max(t, defl)
    kg = int(np.argmax(defl))
    rep["max_deflection"] = {
        "definition": "x(middle node) - mean x(tips)",
        "first_max_t_ms": 1e3 * tm, "first_max_m": dm,
        "first_max_sample_t_ms": 1e3 * tms, "first_max_sample_m": dms,
        "global_max_sample_t_ms": 1e3 * float(t[kg]), "global_max_sample_m": float(defl[kg]),
        "max_diff_vs_initial_x_definition_m": float(np.max(np.abs(defl - defl0))),
    }
    # the same from history.csv, every step (deflection_x: the middle interface point's x minus
    # its start, = the middle node's, the tips being restrained in x): no output-interval limit
    if "deflection_x" in hist:
        tc_, dc_ = hist["time"][coupled], hist["deflection_x"][coupled]
        k1 = next((k for k in range(1, len(dc_) - 1) if dc_[k] >= dc_[k - 1] and dc_[k] > dc_[k + 1]
                   and dc_[k] > 0.5 * dm), None)
        if k1 is not None:
            rep["max_deflection"]["every_step_t_ms"] = 1e3 * float(tc_[k1])
            rep["max_deflection"]["every_step_m"] = float(dc_[k1])
            rep["max_deflection"]["every_step_n"] = int(k1 + 1)
            # the top is flat for a while: the recoil starts when the middle is back upstream by
            # 1 % of the first swing's maximum (the largest deflection before twice the time of
            # the first local maximum)
            top = int(np.argmax(np.where(tc_ <= 2 * tc_[k1], dc_, -np.inf)))
            back = next((k for k in range(top, len(dc_)) if dc_[k] < 0.99 * dc_[top]), None)
            if back is not None:
                rep["max_deflection"]["recoil_1pc_t_ms"] = 1e3 * float(tc_[back])
            rep["max_deflection"]["first_swing_max_m"] = float(dc_[top])
            rep["max_deflection"]["first_swing_max_t_ms"] = 1e3 * float(tc_[top])
    # recoil: first output after the first maximum where the middle moves upstream
    rec = [k for k in range(1, len(t)) if t[k] > tm and vxmid[k] < 0]
    rep["max_deflection"]["recoil_first_output_ms"] = 1e3 * float(t[rec[0]]) if rec else math.nan

    # ---------------------------------------------------------------- 4. final shape
    rl = rods[-1]
    xt_end = 0.5 * (rl["x"][0] + rl["x"][-1])
    late = t >= t[-1] - 8e-3
    rep["final_shape"] = {
        "t_ms": 1e3 * float(rl["t"]), "step": rl["step"],
        "depth_m": float(np.max(rl["x"] - xt_end)),
        "tips_y_m": [float(rl["y"][0]), float(rl["y"][-1])],
        "chord_m": float(abs(rl["y"][-1] - rl["y"][0])),
        "nodes_xy": [[float(a), float(b)] for a, b in zip(rl["x"], rl["y"])],
        "semicircle_depth_m": length / math.pi,
        "deflection_mean_last_8ms_m": float(np.mean(defl[late])),
        "deflection_range_last_8ms_m": [float(defl[late].min()), float(defl[late].max())],
    }

    # ---------------------------------------------------------------- shock track
    # (one read of every snapshot: the same pass checks its fields for the checks below)
    track, snap_bad = [], []
    for sn in snaps:
        _, _, G = load_fields(sn["path"])
        name = os.path.basename(sn["path"])
        snap_bad += [f"{name}:{key}" for key, a in G.items() if not np.all(np.isfinite(a))]
        if G["p"].min() <= 0 or G["rho"].min() <= 0:
            snap_bad.append(f"{name}:non-positive p or rho")
        if sn["time"] < t_hold - 1e-9:
            continue
        tc = sn["time"] - t_hold
        kr = int(np.argmin(np.abs(t - tc)))
        xr = float(rods[kr]["x"][mid]) if abs(t[kr] - tc) < 1e-7 else x_rod
        ln = centre_line(xc, yc, G["p"] / p_inf, y_mid)
        track.append([1e3 * tc, shock_x(xc, ln, threshold, min(xr, x_rod + 0.6))])
    tr = np.array(track)
    rep["shock_track"] = {"definition": "centre-line shock x, same threshold as the held state",
                          "t_ms_x_m": tr.tolist()}
    if len(tr) > 2:
        xs = tr[:, 1]
        moved = np.where(np.abs(xs - xs0) > 0.5 * h)[0]
        rep["shock_track"]["first_move_ms"] = float(tr[moved[0], 0]) if moved.size else math.nan
        # the expansion from the receding rod reaching the shock: the shock's first turn downstream
        # (the last output before it has moved more than one cell downstream of its minimum so far)
        down = math.nan
        for k in range(1, len(xs)):
            kmin = int(np.nanargmin(xs[:k + 1]))
            if xs[k] > xs[kmin] + h:
                down = float(tr[kmin, 0])
                break
        rep["shock_track"]["turns_downstream_ms"] = down
        kmax = int(np.nanargmax(xs))
        rep["shock_track"]["most_downstream"] = [float(tr[kmax, 0]), float(xs[kmax])]
        # first turn back upstream after moving downstream (a compression reaching the shock)
        # (a local maximum more than a cell downstream of the held position, followed by a drop of
        # a quarter cell or more over the next two outputs)
        turn = [k for k in range(1, len(xs) - 1) if xs[k] > xs0 + h and xs[k] >= xs[k - 1]
                and xs[k + 1] < xs[k] and xs[k] - np.nanmin(xs[k + 1:k + 3]) >= 0.25 * h]
        rep["shock_track"]["first_turn_upstream_ms"] = float(tr[turn[0], 0]) if turn else math.nan
        rep["shock_track"]["x_range_m"] = [float(np.nanmin(xs)), float(np.nanmax(xs))]

    # ---------------------------------------------------------------- 6. checks
    c = {}
    ms_ = hist["max_speed"][coupled]
    c["max_speed_dt_over_h"] = float(np.max(ms_ * dt_c / h))
    c["dt_b_holds"] = bool(c["max_speed_dt_over_h"] <= 1.0 + 1e-12)
    kin = hist["kinetic"][coupled]
    c["kinetic_end_J"] = float(kin[-1])
    c["kinetic_max_J"] = float(kin.max())
    c["kinetic_end_over_max"] = float(kin[-1] / kin.max()) if kin.max() > 0 else math.nan
    tail = hist["time"][coupled] >= hist["time"][coupled][-1] - 4e-3
    c["kinetic_max_last_4ms_over_max"] = float(kin[tail].max() / kin.max())
    c["at_rest"] = bool(c["kinetic_max_last_4ms_over_max"] < 0.01)
    c["strain_end_J"] = float(hist["strain"][coupled][-1])
    c["external_work_end_J"] = float(hist["external_work"][coupled][-1])
    c["dissipated_end_J"] = c["external_work_end_J"] - c["kinetic_end_J"] - c["strain_end_J"]
    min_len, max_turn = math.inf, 0.0
    for r in rods:
        dx, dy = np.diff(r["x"]), np.diff(r["y"])
        min_len = min(min_len, float(np.min(np.hypot(dx, dy))))
        ang = np.unwrap(np.arctan2(dy, dx))
        max_turn = max(max_turn, float(np.max(np.abs(np.diff(ang)))))
    L0 = length / n
    c["min_element_length_over_L"] = min_len / L0
    c["max_turn_between_elements_deg"] = math.degrees(max_turn)
    c["no_fold"] = bool(min_len > 0 and max_turn < math.pi / 2)
    bad = []
    for key, v in hist.items():
        if key not in ("phase", "limiter") and key not in ("dt_b", "dt_structure"):
            if np.isnan(v).any():
                bad.append(f"history.csv:{key}")
    for key in ("dt_b", "dt_structure"):
        if key in hist and np.isnan(hist[key]).any():
            bad.append(f"history.csv:{key}")
    for r in rods:
        for key in ("x", "y", "theta", "vx", "vy", "omega"):
            if not np.all(np.isfinite(r[key])):
                bad.append(f"out_{r['index']:05d}:{key}")
    bad += snap_bad
    c["non_finite"] = bad
    c["no_nan"] = not bad
    c["snapshots_checked"] = len(snaps)
    # energy: the work done by the flow = kinetic + strain + what the Newmark scheme dissipates;
    # gamma > 1/2 dissipates, so that part never decreases (to round-off of the work sum)
    diss = hist["external_work"][coupled] - kin - hist["strain"][coupled]
    w_scale = float(np.max(np.abs(hist["external_work"][coupled]))) or 1.0
    step_d = np.diff(diss)
    c["dissipated_min_step_J"] = float(step_d.min()) if step_d.size else 0.0
    c["dissipation_never_decreases"] = bool(step_d.size == 0 or step_d.min() >= -1e-12 * w_scale)
    # cross-pollution: with a leak through the rod its leeward face would see the windward state;
    # the face pressures the rod was loaded with, over its central 80 %, at every output
    face_series = face_pressures(run, rods)
    if face_series:
        c["leeward_face_max_p_over_p_inf"] = max(f[2] for f in face_series) / p_inf
        c["face_jump_min_p_over_p_inf"] = min(f[1] - f[2] for f in face_series) / p_inf
        c["windward_face_min_p_over_p_inf"] = min(f[1] for f in face_series) / p_inf
        c["face_outputs_checked"] = len(face_series)
    rep["checks"] = c

    rep["_series"] = {"t": t, "defl": defl, "vxmid": vxmid, "dfront": dfront, "track": tr,
                      "hist": hist, "coupled": coupled, "xs0": xs0, "rods": rods, "x_rod": x_rod}
    return rep


# ------------------------------------------------------------------------------------ pictures
def history_png(rep, path):
    S = rep["_series"]
    hist, cp = S["hist"], S["coupled"]
    tc = 1e3 * hist["time"][cp]
    fig, axs = plt.subplots(3, 1, figsize=(7.5, 8.5), sharex=True, layout="constrained")
    ax = axs[0]
    ax.plot(1e3 * S["t"], 1e3 * S["defl"], "o-", ms=3, color="C0", label="x(mid) - x(tips)")
    ax.set_ylabel("mid-point deflection (mm)")
    m = rep["max_deflection"]
    tm, dm = m.get("every_step_t_ms", m["first_max_t_ms"]), m.get("every_step_m", m["first_max_m"])
    ax.plot([tm], [1e3 * dm], "v", color="C3", label=f"first max {1e3 * dm:.0f} mm at {tm:.2f} ms")
    if "recoil_1pc_t_ms" in m:
        ax.axvline(m["recoil_1pc_t_ms"], color="C3", ls=":",
                   label=f"recoil starts {m['recoil_1pc_t_ms']:.2f} ms")
    if math.isfinite(rep["waves_meet"]["t_ms"]):
        ax.axvline(rep["waves_meet"]["t_ms"], color="C2", ls=":",
                   label=f"waves meet {rep['waves_meet']['t_ms']:.2f} ms")
    ax.axhline(1e3 * rep["final_shape"]["semicircle_depth_m"], color="grey", ls="--", lw=0.8,
               label="semicircle depth L/pi")
    for tp in PAPER["frames_ms"][1:3]:
        ax.axvline(tp, color="k", lw=0.6, alpha=0.4)
    ax.set_title("flexible rod: vertical grey lines = the paper's 2.80 and 3.60 ms", fontsize=9)
    ax.legend(fontsize=8)
    ax2 = ax.twinx()
    ax2.plot(1e3 * S["t"], S["dfront"], "s--", ms=2.5, color="C2", lw=0.8)
    ax2.set_ylabel(f"wave front to middle (m), |theta| = {THETA_FRONT}", color="C2", fontsize=8)
    ax = axs[1]
    ax.plot(tc, 1e-3 * hist["kinetic"][cp], label="kinetic")
    ax.plot(tc, 1e-3 * hist["strain"][cp], label="strain")
    ax.plot(tc, 1e-3 * (hist["kinetic"][cp] + hist["strain"][cp]), lw=0.8, label="kinetic + strain")
    ax.plot(tc, 1e-3 * hist["external_work"][cp], "--", label="work done by the fluid")
    ax.set_ylabel("energy (kJ per m of span)")
    ax.legend(fontsize=8)
    ax = axs[2]
    tr = S["track"]
    if len(tr):
        ax.plot(tr[:, 0], tr[:, 1], "o-", ms=3, label="bow shock on the centre line")
    ax.plot(1e3 * S["t"], [r["x"][len(r["x"]) // 2] for r in S["rods"]], "s-", ms=2.5,
            label="rod middle x")
    ax.axhline(S["xs0"], color="grey", ls=":", lw=0.8)
    for tp in PAPER["frames_ms"]:
        ax.axvline(tp, color="k", lw=0.6, alpha=0.3)
    ax.set_ylabel("x (m)")
    ax.set_xlabel("time after release (ms); grey lines: the paper's frames")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def frames(run, rep, window, gif):
    here = os.path.dirname(os.path.abspath(__file__))
    t_hold = rep["t_hold_s"]
    times = ",".join(f"{t_hold + 1e-3 * t:.6f}" for t in [0.0] + PAPER["frames_ms"])
    if window is None:
        xs0 = rep["held"]["shock_x_m"]
        x0 = max(0.0, (xs0 if math.isfinite(xs0) else 1.0) - 0.3)
        yc = rep["_series"]["rods"][0]["y"]
        ym = 0.5 * (yc[0] + yc[-1])
        window = f"{x0:.2f},{rep['_series']['x_rod'] + 1.2:.2f},{ym - 1.3:.2f},{ym + 1.3:.2f}"
    out = os.path.join(run, "plots")
    cmd = [sys.executable, os.path.join(here, "plot_run.py"), run, "--out", out,
           "--times", times, "--window", window, "--no-history", "--prefix", "flexible",
           "--release-clock"]
    if gif:
        cmd.append("--gif")
    print(f"{PROG}: frames: {' '.join(cmd)}")
    r = subprocess.run(cmd)
    return {"command": " ".join(cmd), "dir": out, "status": r.returncode, "window": window}


# ------------------------------------------------------------------------------------ report
def clean(o):
    if isinstance(o, dict):
        return {k: clean(v) for k, v in o.items() if not k.startswith("_")}
    if isinstance(o, (list, tuple)):
        return [clean(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, (np.floating, np.integer)):
        return clean(o.item())
    return o


def print_report(rep):
    H, W, M, F, C, T = (rep["held"], rep["waves_meet"], rep["max_deflection"], rep["final_shape"],
                        rep["checks"], rep.get("shock_track", {}))
    pr = print
    pr(f"run {rep['run']}: held {rep['held_steps']} steps to t_hold = {1e3 * rep['t_hold_s']:.3f} ms "
       f"(final residual {rep.get('held_final_residual', math.nan):.3g}), coupled {rep['coupled_steps']} "
       f"steps, dt {rep['coupled_dt_us']['mean']:.2f} us mean (paper 8), wall {rep.get('wall_seconds')} s")
    pr(f"1. held state (M = {H['mach']:.3f}, h = {H['h_m']:g} m): p/p_inf at the middle, 2 cells off: "
       f"windward {H['windward']:.3f}, leeward {H['leeward']:.3f} (paper ~5, ~1); 1/3 cells: "
       f"{H['middle_face_p_over_p_inf']['1_cells']['windward']:.3f}/"
       f"{H['middle_face_p_over_p_inf']['3_cells']['windward']:.3f} and "
       f"{H['middle_face_p_over_p_inf']['1_cells']['leeward']:.3f}/"
       f"{H['middle_face_p_over_p_inf']['3_cells']['leeward']:.3f}; central-80% means "
       f"{H['windward_mean_central_80pc']:.3f} / {H['leeward_mean_central_80pc']:.3f}; "
       f"normal shock {H['normal_shock_p_ratio']:.3f}, pitot {H['pitot_p_ratio']:.3f}")
    pr(f"   bow shock on the centre line at x = {H['shock_x_m']:.4f} m: stand-off "
       f"{H['standoff_m']:.4f} m = {H['standoff_over_length']:.3f} rod lengths")
    meet = (f"at {W['t_ms']:.3f} ms (bracket {[round(v, 3) for v in W.get('bracket_ms', [])]}"
            if math.isfinite(W['t_ms']) else
            "not seen (the front where |theta| > 0.1 rad never comes within one element of "
            "the middle")
    pr(f"2. waves meet {meet}, paper 2.80); "
       f"centre speed peaks at {W['t_centre_speed_max_ms']:.3f} ms ({W['centre_speed_max_m_per_s']:.1f} m/s)")
    pr(f"3. first maximum deflection {1e3 * M['first_max_m']:.1f} mm at {M['first_max_t_ms']:.3f} ms "
       f"(sample {1e3 * M['first_max_sample_m']:.1f} mm at {M['first_max_sample_t_ms']:.2f} ms; paper "
       f"~3.60 ms); global max sample {1e3 * M['global_max_sample_m']:.1f} mm at "
       f"{M['global_max_sample_t_ms']:.2f} ms; every step (history.csv): "
       f"{1e3 * M.get('every_step_m', math.nan):.1f} mm at {M.get('every_step_t_ms', math.nan):.3f} ms"
       f" (top of the first swing {1e3 * M.get('first_swing_max_m', math.nan):.1f} mm at "
       f"{M.get('first_swing_max_t_ms', math.nan):.3f} ms), back upstream by 1 % of it at "
       f"{M.get('recoil_1pc_t_ms', math.nan):.3f} ms; recoil (middle moving upstream) first seen at "
       f"{M['recoil_first_output_ms']:.2f} ms")
    pr(f"4. final shape at {F['t_ms']:.2f} ms: depth {1e3 * F['depth_m']:.1f} mm, chord "
       f"{F['chord_m']:.4f} m (semicircle: depth {1e3 * F['semicircle_depth_m']:.1f} mm); deflection over "
       f"the last 8 ms {1e3 * F['deflection_range_last_8ms_m'][0]:.0f}..."
       f"{1e3 * F['deflection_range_last_8ms_m'][1]:.0f} mm, mean {1e3 * F['deflection_mean_last_8ms_m']:.1f}")
    if T:
        def r3(v):
            return [r3(u) for u in v] if isinstance(v, (list, tuple)) else (
                round(v, 3) if isinstance(v, float) and math.isfinite(v) else v)
        pr(f"   shock track (centre line, x in m, t in ms): first moves at "
           f"{r3(T.get('first_move_ms'))}, turns downstream at {r3(T.get('turns_downstream_ms'))}, "
           f"most downstream {r3(T.get('most_downstream'))}, first turns back upstream at "
           f"{r3(T.get('first_turn_upstream_ms'))}, x range {r3(T.get('x_range_m'))}")
    if "face_jump_min_p_over_p_inf" in C:
        pr(f"5. faces (central 80 %, {C['face_outputs_checked']} outputs): leeward p/p_inf at most "
           f"{C['leeward_face_max_p_over_p_inf']:.3f}, windward at least "
           f"{C['windward_face_min_p_over_p_inf']:.3f}, jump at least "
           f"{C['face_jump_min_p_over_p_inf']:.3f} (a leak through the rod would close it)")
    pr(f"   energy: work done by the flow {C['external_work_end_J']:.1f} J/m = kinetic "
       f"{C['kinetic_end_J']:.1f} + strain {C['strain_end_J']:.1f} + dissipated "
       f"{C['dissipated_end_J']:.1f}; dissipation "
       f"{'never decreases' if C['dissipation_never_decreases'] else 'DECREASES'} (smallest step "
       f"{C['dissipated_min_step_J']:.3g} J/m)")
    pr(f"6. checks: max |v_S| dt / h = {C['max_speed_dt_over_h']:.4f} ({'ok' if C['dt_b_holds'] else 'FAIL'}); "
       f"kinetic end/max = {C['kinetic_end_over_max']:.4f}, last-4-ms max/max = "
       f"{C['kinetic_max_last_4ms_over_max']:.4f} ({'at rest' if C['at_rest'] else 'NOT at rest'}); "
       f"min element length / L = {C['min_element_length_over_L']:.4f}, max turn between elements "
       f"{C['max_turn_between_elements_deg']:.1f} deg ({'no fold' if C['no_fold'] else 'FOLD'}); "
       f"non-finite: {C['non_finite'] or 'none'} ({C['snapshots_checked']} snapshots)")


def headline(rep):
    """The headline figures of a run of this case, for summary.json's "flexible" block."""
    H, W, M, F, C, T = (rep["held"], rep["waves_meet"], rep["max_deflection"], rep["final_shape"],
                        rep["checks"], rep.get("shock_track", {}))
    P = PAPER
    return clean({
        "definitions": "scripts/analyze_flexible.py; docs/validation.md, the flexible structure",
        "times": "ms after the release",
        "held": {"windward_p_over_p_inf": H["windward"], "leeward_p_over_p_inf": H["leeward"],
                 "paper_windward": P["p_windward"], "paper_leeward": P["p_leeward"],
                 "shock_x_m": H["shock_x_m"], "standoff_m": H["standoff_m"],
                 "hold_s": rep["t_hold_s"], "final_residual": rep.get("held_final_residual")},
        "waves_meet_ms": W["t_ms"], "paper_waves_meet_ms": P["t_meet_ms"],
        "max_deflection_ms": M.get("every_step_t_ms", M["first_max_t_ms"]),
        "max_deflection_m": M.get("every_step_m", M["first_max_m"]),
        "recoil_starts_ms": M.get("recoil_1pc_t_ms"),
        "paper_max_deflection_ms": P["t_max_deflection_ms"],
        "shock_turns_back_upstream_ms": T.get("first_turn_upstream_ms"),
        "paper_compression_at_shock_ms": P["t_compression_at_shock_ms"],
        "final": {"t_ms": F["t_ms"], "depth_m": F["depth_m"], "chord_m": F["chord_m"],
                  "deflection_range_last_8ms_m": F["deflection_range_last_8ms_m"]},
        "checks": {k: C.get(k) for k in (
            "max_speed_dt_over_h", "dt_b_holds", "no_fold", "no_nan",
            "leeward_face_max_p_over_p_inf", "face_jump_min_p_over_p_inf",
            "dissipation_never_decreases", "kinetic_end_over_max",
            "kinetic_max_last_4ms_over_max", "at_rest")},
        "pictures": "plots/flexible_history.png, plots/flexible_t+*.png, plots/flexible.gif",
    })


def merge_summary(run, block):
    """Adds block as "flexible" to RUN/summary.json, atomically (a .partial renamed over it)."""
    path = os.path.join(run, "summary.json")
    if not os.path.isfile(path):
        die(f"--summary: no {path} (the coordinator writes it at the end of a run)")
    with open(path) as f:
        try:
            summary = json.load(f)
        except json.JSONDecodeError as e:
            die(f"--summary: {path} is not JSON ({e}); left as it is")
    summary["flexible"] = block
    tmp = path + ".partial"
    with open(tmp, "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("run", metavar="RUN_DIR")
    ap.add_argument("--summary", action="store_true",
                    help='also put the headline figures into RUN_DIR/summary.json ("flexible")')
    ap.add_argument("--no-frames", action="store_true", help="no pressure frames, no GIF")
    ap.add_argument("--no-gif", action="store_true", help="frames but no GIF")
    ap.add_argument("--window", metavar="x0,x1,y0,y1", help="frame window (default: rod + bow shock)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.run):
        die(f"no folder {a.run}")
    rep = analyze(a.run, a)
    os.makedirs(os.path.join(a.run, "plots"), exist_ok=True)
    png = os.path.join(a.run, "plots", "flexible_history.png")
    history_png(rep, png)
    rep["history_png"] = png
    if not a.no_frames:
        rep["frames"] = frames(a.run, rep, a.window, not a.no_gif)
    print_report(rep)
    out = os.path.join(a.run, "flexible_report.json")
    with open(out + ".partial", "w") as f:
        json.dump(clean(rep), f, indent=1)
    os.replace(out + ".partial", out)
    if a.summary:
        merge_summary(a.run, headline(rep))
    print(f"{PROG}: wrote {out} and {png}" + (", and the \"flexible\" block of summary.json"
                                               if a.summary else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
