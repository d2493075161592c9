"""The flexible case's report: the printout, the JSON of every figure, summary.json's block."""
import json
import math
import os

import numpy as np

from . import PAPER, AnalysisError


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
        raise AnalysisError(f"--summary: no {path} (the coordinator writes it at the end of a "
                            "run)")
    with open(path) as f:
        try:
            summary = json.load(f)
        except json.JSONDecodeError as e:
            raise AnalysisError(f"--summary: {path} is not JSON ({e}); left as it is")
    summary["flexible"] = block
    tmp = path + ".partial"
    with open(tmp, "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
