"""The analysis of a run of the paper's flexible case (cases/flexible.textproto, docs/method.md
4.2; definitions in docs/validation.md, "The flexible structure"): `python3 -m thinfsi.flexible
RUN_DIR`, or scripts/analyze_flexible.py.

    inputs    the run's history, rod outputs and face pressures (on thinfsi.run)
    sampling  bilinear sampling, the centre line, the shock position, the wave front
    analysis  the figures: held state, waves meet, maximum deflection, final shape, shock track,
              checks
    figures   flexible_history.png and the frames at the paper's times (through thinfsi.plot)
    report    the printout, flexible_report.json and summary.json's "flexible" block
    cli       the command line

Needs numpy, h5py and matplotlib.
"""
PROG = "analyze_flexible"
THETA_FRONT = 0.1  # rad: the rotation that marks the flexural wave front
PAPER = {  # docs/method.md 4.2 and the paper's section 5.2, times after the release
    "p_windward": 5.0, "p_leeward": 1.0, "t_meet_ms": 2.80, "t_max_deflection_ms": 3.60,
    "t_compression_at_shock_ms": 8.40, "t_settled_ms": 24.40, "dt_us": 8.0,
    "frames_ms": [1.20, 2.80, 3.60, 5.20, 6.80, 8.40, 24.40],
}


class AnalysisError(Exception):
    """The run cannot be analysed as the flexible case; the message says why."""
