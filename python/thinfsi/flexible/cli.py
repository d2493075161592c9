"""Analysis of a finished run of the paper's flexible case (cases/flexible.textproto, docs/method.md 4.2).

usage: analyze_flexible.py RUN_DIR [--summary] [--no-frames] [--window x0,x1,y0,y1] [--no-gif]

Reads RUN_DIR/history.csv, RUN_DIR/out_NNNNN.structure.csv and .structure.h5 (the rod's nodes and
face pressures at each output) and RUN_DIR/fields_NNNNNN.h5 (docs/output.md), prints a report and
writes
  RUN_DIR/flexible_report.json          every number printed, with the series behind them
  RUN_DIR/plots/flexible_history.png    mid-point deflection, rod energies, shock on the centre line
  RUN_DIR/plots/flexible_t+T.png        pressure at the paper's times T (ms after the release,
                                        via thinfsi.plot), and flexible.gif over the whole run
With --summary (the launcher passes it) the headline figures also go into RUN_DIR/summary.json as
its "flexible" block (the file is rewritten atomically; nothing else in it changes).
Also `python3 -m thinfsi.flexible RUN_DIR ...` (the installed package). Exit status: 0 done, 2
a run that cannot be analysed (the message says why).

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
import json
import os
import sys

from ..run import Run, RunError
from . import PROG, AnalysisError
from .analysis import Analysis
from .figures import frames, history_png
from .report import clean, headline, merge_summary, print_report


def analyze(a):
    run = Run(a.run)
    rep = Analysis(run).report()
    os.makedirs(run.file("plots"), exist_ok=True)
    png = os.path.join(run.path, "plots", "flexible_history.png")
    history_png(rep, png)
    rep["history_png"] = png
    if not a.no_frames:
        rep["frames"] = frames(run, rep, a.window, not a.no_gif)
    print_report(rep)
    out = run.file("flexible_report.json")
    with open(out + ".partial", "w") as f:
        json.dump(clean(rep), f, indent=1)
    os.replace(out + ".partial", out)
    if a.summary:
        merge_summary(run.path, headline(rep))
    print(f"{PROG}: wrote {out} and {png}" + (", and the \"flexible\" block of summary.json"
                                               if a.summary else ""))
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("run", metavar="RUN_DIR")
    ap.add_argument("--summary", action="store_true",
                    help='also put the headline figures into RUN_DIR/summary.json ("flexible")')
    ap.add_argument("--no-frames", action="store_true", help="no pressure frames, no GIF")
    ap.add_argument("--no-gif", action="store_true", help="frames but no GIF")
    ap.add_argument("--window", metavar="x0,x1,y0,y1", help="frame window (default: rod + bow shock)")
    a = ap.parse_args(argv)
    try:
        return analyze(a)
    except (AnalysisError, RunError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
