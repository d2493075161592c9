"""What the pictures share: the messages, the run's units and the free-stream reference."""
import sys

import numpy as np

from ..run import RunError

PROG = "plot_run"


def note(msg):
    print(f"{PROG}: {msg}")


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


class Units:
    """SI runs (p_inf of order 1e5 Pa) get ms and metres; nondimensional runs the case's units."""

    def __init__(self, p_inf, t_max):
        self.si = p_inf > 100.0
        self.ms = self.si and t_max < 1.0

    def t(self, t):
        return t * 1e3 if self.ms else t

    def t_label(self):
        return "t (ms)" if self.ms else ("t (s)" if self.si else "t")

    def t_text(self, t):
        return f"{t * 1e3:.3f} ms" if self.ms else (f"{t:.4g} s" if self.si else f"{t:.4g}")

    def length(self):
        return " (m)" if self.si else ""


def free_stream(snap, dataset):
    """The median of the upstream-most column of cells of `dataset` in the snapshot."""
    col = snap.field(dataset)[:, 0]
    col = col[np.isfinite(col)]
    if col.size == 0:
        raise RunError(f"{snap.path}: the upstream column of /fields/{dataset} has no finite value")
    return float(np.median(col))


def structure_points(run, index):
    """(StructureOutput, points) of the structure output `index`, or None when there is nothing
    to draw (no file, no x and y columns, or an unreadable file: that one with a warning)."""
    try:
        out = run.structure_output(index)
    except RunError as e:
        warn(f"{e}; the structure is not drawn")
        return None
    if out is None or out.points is None:
        return None
    return out, out.points
