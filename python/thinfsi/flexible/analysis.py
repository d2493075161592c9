"""The figures of the flexible case, one method per section of the report (the definitions:
the module docstring of thinfsi.flexible.cli, and docs/validation.md, "The flexible
structure"). Analysis(run).report() returns them as one dict."""
import math
import os

import numpy as np

from . import PAPER, THETA_FRONT, AnalysisError, inputs
from .sampling import bilinear, centre_line, first_local_max, front_distance, shock_x


class Analysis:
    """The figures of one run (a thinfsi.run.Run); each section reads what the earlier ones
    left on self and adds its part to self.rep."""

    def __init__(self, run):
        self.run = run
        self.hist = inputs.history(run)
        self.rods = inputs.rods(run)
        self.snaps = inputs.snapshots(run)

    def report(self):
        self.steps()
        self.held_state()
        self.rod_series()
        self.waves_meet()
        self.max_deflection()
        self.final_shape()
        self.shock_track()
        self.checks()
        S = self
        self.rep["_series"] = {"t": S.t, "defl": S.defl, "vxmid": S.vxmid, "dfront": S.dfront,
                               "track": S.tr, "hist": S.hist, "coupled": S.coupled, "xs0": S.xs0,
                               "rods": S.rods, "x_rod": S.x_rod}
        return self.rep

    def steps(self):
        """The run's steps, clocks and time steps."""
        run, hist = self.run, self.hist
        held, coupled = hist.held, hist.coupled
        if not coupled.any():
            raise AnalysisError(f"{hist.path} has no coupled step: the run did not reach the "
                                "release")
        t_hold = hist.hold_time()
        rep = {"run": os.path.abspath(run.path), "paper": PAPER, "t_hold_s": t_hold,
               "held_steps": int(held.sum()), "coupled_steps": int(coupled.sum())}
        s = run.summary
        if s is not None:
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
        self.rep, self.coupled, self.t_hold, self.dt_c = rep, coupled, t_hold, dt_c

    def held_state(self):
        """1. The held steady state: face pressures and the bow shock at the release."""
        rep, rods, snaps, t_hold = self.rep, self.rods, self.snaps, self.t_hold
        r0 = rods[0]
        n = len(r0["x"]) - 1
        mid = n // 2
        s_ref = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r0["x"]), np.diff(r0["y"])))])
        length = float(s_ref[-1])
        x_rod, y_mid = float(r0["x"][mid]), float(r0["y"][mid])
        snap0 = min(snaps, key=lambda s: abs(s.time - t_hold))
        xf, yf, F = snap0.xf, snap0.yf, snap0.fields(("p", "rho", "u", "v"))
        xc, yc = 0.5 * (xf[1:] + xf[:-1]), 0.5 * (yf[1:] + yf[:-1])
        h = float(min(np.diff(xf).min(), np.diff(yf).min()))
        p_inf = float(np.median(F["p"][:, 0]))
        rho_inf, u_inf = float(np.median(F["rho"][:, 0])), float(np.median(F["u"][:, 0]))
        gamma = snap0.gamma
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
            "snapshot": os.path.basename(snap0.path), "fluid_time_s": snap0.time,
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
        self.r0, self.n, self.mid, self.s_ref, self.length = r0, n, mid, s_ref, length
        self.x_rod, self.y_mid, self.xc, self.yc, self.h = x_rod, y_mid, xc, yc, h
        self.p_inf, self.threshold, self.xs0 = p_inf, threshold, xs0

    def rod_series(self):
        """The rod's middle and wave front at each output."""
        rep, rods, mid, s_ref = self.rep, self.rods, self.mid, self.s_ref
        t = np.array([r["t"] for r in rods])
        xtips = np.array([0.5 * (r["x"][0] + r["x"][-1]) for r in rods])
        xmid = np.array([r["x"][mid] for r in rods])
        defl = xmid - xtips
        defl0 = xmid - xmid[0]
        vxmid = np.array([r["vx"][mid] for r in rods])
        dfront = np.array([front_distance(r["theta"], s_ref) for r in rods])
        dt_out = float(np.median(np.diff(t))) if len(t) > 1 else math.nan
        rep["output_interval_ms"] = 1e3 * dt_out
        self.t, self.defl, self.defl0, self.vxmid, self.dfront = t, defl, defl0, vxmid, dfront

    def waves_meet(self):
        """2. When the flexural waves from the two tips meet at the middle."""
        rep, rods, t, dfront, defl, vxmid = (self.rep, self.rods, self.t, self.dfront, self.defl,
                                             self.vxmid)
        length, n = self.length, self.n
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

    def max_deflection(self):
        """3. The first maximum deflection and the recoil."""
        rep, hist, coupled, t, defl, defl0, vxmid = (self.rep, self.hist, self.coupled, self.t,
                                                     self.defl, self.defl0, self.vxmid)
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

    def final_shape(self):
        """4. The shape at the end of the run."""
        rep, rods, t, defl, length = self.rep, self.rods, self.t, self.defl, self.length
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

    def shock_track(self):
        """The bow shock on the centre line at each snapshot (one read of every snapshot: the
        same pass checks its fields for `checks`)."""
        rep, rods, snaps, t, t_hold = self.rep, self.rods, self.snaps, self.t, self.t_hold
        mid, x_rod, xc, yc, y_mid = self.mid, self.x_rod, self.xc, self.yc, self.y_mid
        p_inf, threshold, xs0, h = self.p_inf, self.threshold, self.xs0, self.h
        track, snap_bad = [], []
        for sn in snaps:
            G = sn.fields(("p", "rho", "u", "v"))
            name = os.path.basename(sn.path)
            snap_bad += [f"{name}:{key}" for key, a in G.items() if not np.all(np.isfinite(a))]
            if G["p"].min() <= 0 or G["rho"].min() <= 0:
                snap_bad.append(f"{name}:non-positive p or rho")
            if sn.time < t_hold - 1e-9:
                continue
            tc = sn.time - t_hold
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
        self.tr, self.snap_bad = tr, snap_bad

    def checks(self):
        """6. The checks: dt_b, rest, folds, non-finite values, energy, the faces."""
        rep, run, hist, coupled, dt_c, h = (self.rep, self.run, self.hist, self.coupled, self.dt_c,
                                            self.h)
        rods, snaps, snap_bad, length, n, p_inf = (self.rods, self.snaps, self.snap_bad,
                                                   self.length, self.n, self.p_inf)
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
        face_series = inputs.face_pressures(run, rods)
        if face_series:
            c["leeward_face_max_p_over_p_inf"] = max(f[2] for f in face_series) / p_inf
            c["face_jump_min_p_over_p_inf"] = min(f[1] - f[2] for f in face_series) / p_inf
            c["windward_face_min_p_over_p_inf"] = min(f[1] for f in face_series) / p_inf
            c["face_outputs_checked"] = len(face_series)
        rep["checks"] = c
