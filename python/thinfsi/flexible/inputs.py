"""The run's inputs to the analysis, from thinfsi.run, with the checks the analysis needs."""
import numpy as np

from . import AnalysisError


def history(run):
    """history.csv (a thinfsi.run.History), which must have steps."""
    h = run.history
    if h is None:
        raise AnalysisError(f"no {run.file('history.csv')}: the coordinator writes it; is "
                            f"{run.path} a finished coupled run?")
    if h.rows == 0:
        raise AnalysisError(f"{h.path} is empty")
    return h


def rods(run):
    """Every out_NNNNN.structure.csv of the rod service, as dicts: index, t (the coupled clock),
    step and one array per column (x, y, theta, vx, vy, omega)."""
    out = []
    for o in run.structure_outputs():
        if "theta" not in o:
            raise AnalysisError(f"{o.path}: no theta column: this analysis reads the rod "
                                "service's output")
        out.append({"index": o.index, "t": o.time, "step": o.step, **o.columns})
    if not out:
        raise AnalysisError(f"no out_NNNNN.structure.csv in {run.path}: the structure service "
                            "writes one per output")
    return out


def snapshots(run):
    snaps = run.snapshots
    if not snaps:
        raise AnalysisError(f"no fields_NNNNNN.h5 in {run.path}")
    return snaps


def face_pressures(run, rods):
    """(t, mean windward, mean leeward) face pressure over the central 80 % of the rod at each
    output, from out_NNNNN.structure.h5 (p_plus: the + normal's side, which faces upstream)."""
    out = []
    for r in rods:
        d = run.structure_h5(r["index"], ("rod/quadrature_points", "rod/p_plus", "rod/p_minus"))
        if d is None:
            continue
        q = d["rod/quadrature_points"].reshape(-1, 2)
        pp, pm = d["rod/p_plus"], d["rod/p_minus"]
        # the central 80 %: the quadrature points run along the rod from node 0 to the last
        s = (np.arange(len(q)) + 0.5) / len(q)
        mid = np.abs(s - 0.5) <= 0.4
        if len(pp) == len(q) and np.any(pp[mid] != 0):  # the first output precedes any load
            out.append((r["t"], float(np.mean(pp[mid])), float(np.mean(pm[mid]))))
    return out
