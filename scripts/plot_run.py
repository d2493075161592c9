#!/usr/bin/python3
"""Pictures of a coupled run's output folder (docs/plots.md).

usage: plot_run.py RUN_DIR [--out DIR] [--times t1,t2,...] [--field p|rho|mach] [--gif]
                   [--p-inf P] [--window x0,x1,y0,y1] [--no-fields] [--no-history]
                   [--prefix NAME] [--release-clock]

Writes into RUN_DIR/plots/ (or --out DIR):
  pressure_t<time>.png   filled contours of p/p_inf of each snapshot fields_NNNNNN.h5 (or of the
                         snapshots nearest --times), the rod drawn on top from out_NNNNN.structure.csv
                         (density_t*.png for --field rho, mach_t*.png for --field mach)
  history.png            dt and its limiter, structure energies, max interface speed (history.csv)
                         and the rod's mid-point deflection (out_NNNNN.structure.csv) over time
  pressure.gif           with --gif: the field over all snapshots (needs python3-pil)
  --prefix NAME replaces "pressure" (or "density", "mach") in those names; --release-clock names the
  pictures by the time after the release in ms instead, NAME_t+2.80ms.png (cases with a hold).

Times (titles, file names, --times) are the fluid's clock, the `time` attribute of the snapshots:
it runs through the held phase, so for a case with a hold the release is at t = hold time.

Exit status: 0 done, 2 a missing folder or file or a bad option (the message says which and what
writes it), 130 interrupted. Uses only python3-numpy, python3-h5py, python3-matplotlib (and
python3-pil for --gif).
"""
import argparse
import csv
import glob
import importlib
import json
import math
import os
import re
import sys

PROG = "plot_run"
FIELDS = {  # option -> (dataset, file prefix, label, normalised by the free stream)
    "p": ("p", "pressure", "p / p$_\\infty$", True),
    "rho": ("rho", "density", "$\\rho$ / $\\rho_\\infty$", True),
    "mach": ("mach", "mach", "Mach number", False),
}


class UserError(Exception):
    """A problem with the input the user can fix: reported as one message, no traceback."""


def note(msg):
    print(f"{PROG}: {msg}")


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import colors, ticker
except ImportError as e:  # pragma: no cover - depends on the machine
    package = {"numpy": "python3-numpy", "PIL": "python3-pil"}.get(e.name, "python3-matplotlib")
    print(f"{PROG}: error: the Python module {e.name} is missing: apt-get install {package}",
          file=sys.stderr)
    sys.exit(2)
try:
    import h5py
except ImportError:  # pragma: no cover
    h5py = None


# --------------------------------------------------------------------------------------- inputs
class Snapshot:
    def __init__(self, path, index):
        self.path, self.index = path, index
        try:
            with h5py.File(path, "r") as f:
                self.time = float(f.attrs["time"])
                self.step = int(f.attrs.get("step", -1))
                self.xf = np.asarray(f["grid/x"], dtype=float)
                self.yf = np.asarray(f["grid/y"], dtype=float)
                self.names = set(f["fields"].keys()) if "fields" in f else set()
        except (OSError, KeyError) as e:
            raise UserError(f"cannot read the snapshot {path}: {e} (the fluid service writes "
                            "fields_NNNNNN.h5; is the file from this version? see docs/output.md)")

    def field(self, name):
        if name not in self.names:
            raise UserError(f"{self.path} has no dataset /fields/{name} "
                            f"(it has: {', '.join(sorted(self.names)) or 'none'})")
        try:
            with h5py.File(self.path, "r") as f:
                a = np.asarray(f["fields/" + name], dtype=float)
        except OSError as e:
            raise UserError(f"cannot read /fields/{name} from {self.path}: {e}")
        if a.shape != (len(self.yf) - 1, len(self.xf) - 1):
            raise UserError(f"{self.path}: /fields/{name} has shape {a.shape}, expected "
                            f"(ny, nx) = ({len(self.yf) - 1}, {len(self.xf) - 1})")
        return a


def find_snapshots(run):
    paths = sorted(glob.glob(os.path.join(run, "fields_[0-9][0-9][0-9][0-9][0-9][0-9].h5")))
    return [Snapshot(p, int(os.path.basename(p)[7:13])) for p in paths]


def read_structure(run, index):
    """(time, x, y) of the structure output number `index`, or None when there is nothing to draw.

    The rod service writes `# t = T, step N` then `x,y,theta,vx,vy,omega` (one row per node); the
    rigid service `# time T step N` then `x,y,nx,ny,p_plus,p_minus` (one row per quadrature point).
    Anything without x and y columns is not drawn."""
    path = os.path.join(run, f"out_{index:05d}.structure.csv")
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            first = f.readline()
            rows = list(csv.reader(f))
    except OSError as e:
        warn(f"cannot read {path}: {e}")
        return None
    m = re.search(r"(?:t\s*=|time)\s*([-+0-9.eEinfa]+)", first)
    time = float(m.group(1)) if m else math.nan
    if not rows:
        return None
    header = [h.strip() for h in rows[0]]
    if "x" not in header or "y" not in header:
        return None
    ix, iy = header.index("x"), header.index("y")
    try:
        pts = np.array([[float(r[ix]), float(r[iy])] for r in rows[1:] if r], dtype=float)
    except (ValueError, IndexError):
        warn(f"{path}: unreadable rows, the structure is not drawn")
        return None
    if pts.size == 0:
        return None
    return time, pts[:, 0], pts[:, 1], header


def read_history(run):
    path = os.path.join(run, "history.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for key in (rows[0].keys() if rows else []):
        if key == "phase" or key == "limiter":
            cols[key] = [r.get(key) or "" for r in rows]
            continue
        vals = []
        for r in rows:
            try:
                vals.append(float(r.get(key)))
            except (TypeError, ValueError):
                vals.append(math.nan)
        cols[key] = np.array(vals)
    return cols


# ------------------------------------------------------------------------------------ helpers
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


def hold_time(history):
    """The fluid time at the release: the last held step's time (0 without a held phase)."""
    if history is None or "phase" not in history or "time" not in history:
        return 0.0
    held = [t for ph, t in zip(history["phase"], history["time"]) if ph == "held"]
    return float(held[-1]) if held else 0.0


def free_stream(snap, dataset):
    col = snap.field(dataset)[:, 0]
    col = col[np.isfinite(col)]
    if col.size == 0:
        raise UserError(f"{snap.path}: the upstream column of /fields/{dataset} has no finite value")
    return float(np.median(col))


def time_name(t, taken):
    for digits in (5, 7, 9, 12):
        name = f"{t:.{digits}f}"
        if name not in taken:
            return name
    return f"{t:.12f}_{len(taken)}"


def figure_size(xlim, ylim):
    lx, ly = xlim[1] - xlim[0], ylim[1] - ylim[0]
    longest = 6.0
    w, h = (longest, longest * ly / lx) if lx >= ly else (longest * lx / ly, longest)
    w, h = max(w, 2.5), max(h, 2.0)
    return w + 1.6, h + 1.0  # the colour bar and the title


# ------------------------------------------------------------------------------------- fields
class FieldPlotter:
    def __init__(self, run, snaps, field, norm_value, units, t_hold, window):
        self.run, self.snaps, self.units, self.t_hold = run, snaps, units, t_hold
        self.dataset, self.prefix, self.label, self.normalised = FIELDS[field]
        self.norm_value = norm_value if self.normalised else 1.0
        s0 = snaps[0]
        self.xc = 0.5 * (s0.xf[1:] + s0.xf[:-1])
        self.yc = 0.5 * (s0.yf[1:] + s0.yf[:-1])
        self.xlim = (window[0], window[1]) if window else (s0.xf[0], s0.xf[-1])
        self.ylim = (window[2], window[3]) if window else (s0.yf[0], s0.yf[-1])
        self.cmap = plt.get_cmap("turbo" if "turbo" in plt.colormaps() else "jet")
        self.levels = None

    def values(self, snap):
        return snap.field(self.dataset) / self.norm_value

    def set_levels(self, snaps):
        """One set of levels for all pictures, so that colours compare between times: the 0.1 and
        99.9 percentiles over the snapshots (a lone cell beside the rod does not stretch them)."""
        lo, hi = math.inf, -math.inf
        ix = (self.xc >= self.xlim[0]) & (self.xc <= self.xlim[1])
        iy = (self.yc >= self.ylim[0]) & (self.yc <= self.ylim[1])
        for s in snaps:
            v = self.values(s)[np.ix_(iy, ix)]
            v = v[np.isfinite(v)]
            if v.size:
                lo, hi = min(lo, np.percentile(v, 0.1)), max(hi, np.percentile(v, 99.9))
        if not math.isfinite(lo):
            lo, hi = 0.0, 1.0
        if hi - lo < 1e-9 * max(1.0, abs(hi)):
            lo, hi = lo - 0.5 * max(abs(lo), 1e-3) * 0.1, hi + 0.5 * max(abs(hi), 1e-3) * 0.1
        self.levels = ticker.MaxNLocator(nbins=24).tick_values(lo, hi)
        self.norm = colors.BoundaryNorm(self.levels, self.cmap.N, extend="both")

    def new_figure(self):
        fig, ax = plt.subplots(figsize=figure_size(self.xlim, self.ylim), layout="constrained")
        sm = plt.cm.ScalarMappable(norm=self.norm, cmap=self.cmap)
        cb = fig.colorbar(sm, ax=ax, extend="both", shrink=0.9, pad=0.02)
        cb.set_label(self.label)
        cb.locator = ticker.MaxNLocator(nbins=8)
        cb.update_ticks()
        return fig, ax

    def draw(self, ax, snap):
        ax.clear()
        v = self.values(snap)
        ax.contourf(self.xc, self.yc, np.ma.masked_invalid(v), levels=self.levels, cmap=self.cmap,
                    norm=self.norm, extend="both")
        rod = read_structure(self.run, snap.index)
        if rod is not None:
            ax.plot(rod[1], rod[2], color="black", lw=2.0, solid_capstyle="round")
        ax.set_xlim(*self.xlim)
        ax.set_ylim(*self.ylim)
        ax.set_aspect("equal")
        ax.set_xlabel("x" + self.units.length())
        ax.set_ylabel("y" + self.units.length())
        u = self.units
        title = f"{self.label},  t = {u.t_text(snap.time)}"
        if self.t_hold > 0:
            after = snap.time - self.t_hold
            title += (f"  ({u.t_text(after)} after release)" if after >= -1e-12 * self.t_hold
                      else "  (held)")
        if snap.step >= 0:
            title += f",  step {snap.step}"
        ax.set_title(title, fontsize=10)

    def png(self, snap, path):
        fig, ax = self.new_figure()
        self.draw(ax, snap)
        fig.savefig(path, dpi=110)
        plt.close(fig)

    def gif(self, path):
        from matplotlib import animation

        fig, ax = self.new_figure()
        writer = animation.PillowWriter(fps=4)
        with writer.saving(fig, path, dpi=80):
            for s in self.snaps:
                self.draw(ax, s)
                writer.grab_frame()
        plt.close(fig)


def nearest(snaps, times):
    chosen = []
    for t in times:
        s = min(snaps, key=lambda s: abs(s.time - t))
        note(f"t = {t:g}: nearest snapshot {os.path.basename(s.path)} (t = {s.time:.6g})")
        if s not in chosen:
            chosen.append(s)
    return chosen


# ------------------------------------------------------------------------------------ history
def deflection(run, t_hold):
    """Times (fluid clock), the middle point's x and y minus their first values, and which point,
    from the structure files (the rod's nodes; any file with x and y columns)."""
    paths = sorted(glob.glob(os.path.join(run, "out_[0-9][0-9][0-9][0-9][0-9].structure.csv")))
    ts, dx, dy, first, which = [], [], [], None, ""
    for p in paths:
        rod = read_structure(run, int(os.path.basename(p)[4:9]))
        if rod is None:
            continue
        t, x, y, header = rod
        k = len(x) // 2
        if first is None:
            first = (x[k], y[k])
            which = f"{'node' if 'theta' in header else 'point'} {k} of 0..{len(x) - 1}"
        ts.append(t + t_hold if math.isfinite(t) else math.nan)
        dx.append(x[k] - first[0])
        dy.append(y[k] - first[1])
    return np.array(ts), np.array(dx), np.array(dy), which


def plot_history(run, history, units, t_hold, path):
    panels = []
    h = history or {}
    t = h.get("time")
    phase = h.get("phase")
    if t is not None and phase is not None:
        t = np.where(np.array(phase) == "coupled", t + t_hold, t)
    coupled = (np.array(phase) == "coupled") if phase is not None else None
    if t is not None and "dt" in h and np.isfinite(h["dt"]).any():
        panels.append("dt")
    if t is not None and any(k in h and np.nanmax(np.abs(h[k]), initial=0.0) > 0
                             for k in ("fx", "fy")):
        panels.append("force")
    energy_keys = [k for k in ("kinetic", "strain", "membrane", "bending", "external_work")
                   if k in h and np.nanmax(np.abs(h[k]), initial=0.0) > 0]
    if t is not None and energy_keys:
        panels.append("energy")
    if t is not None and "max_speed" in h and np.nanmax(h["max_speed"], initial=0.0) > 0:
        panels.append("speed")
    td, dx, dy, which = deflection(run, t_hold)
    big_x = np.nanmax(np.abs(dx), initial=0.0)
    big_y = np.nanmax(np.abs(dy), initial=0.0)
    if td.size >= 2 and max(big_x, big_y) > 0:
        panels.append("deflection")
    skipped = [what for what, kind in (("force", "force"), ("energies", "energy"),
                                       ("interface speed", "speed"),
                                       ("mid-point deflection", "deflection"))
               if kind not in panels]
    if skipped and panels:
        note(f"history.png: no {', '.join(skipped)} panel (no data, or zero throughout: "
             "a structure at rest, or no rod node files)")
    if not panels:
        return False

    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.3 * len(panels) + 0.8),
                             layout="constrained", squeeze=False)
    axes = axes[:, 0]
    tt = units.t(t) if t is not None else None
    # The structure's panels cover the coupled phase only (during a hold nothing moves), so they
    # share their own time axis; the dt panel shows the whole run, the hold included.
    coupled_axes = [ax for ax, k in zip(axes, panels) if k != "dt"]
    for ax in coupled_axes[1:]:
        ax.sharex(coupled_axes[0])
    span = []
    if tt is not None and coupled is not None and coupled.any():
        span = [units.t(t_hold), np.nanmax(tt[coupled])]
    elif td.size:
        span = [np.nanmin(units.t(td)), np.nanmax(units.t(td))]
    for ax, kind in zip(axes, panels):
        if kind == "dt":
            ax.plot(tt, h["dt"], color="black", lw=1.2, label="dt taken", zorder=3)
            for key, lab, c in (("dt_fluid", "fluid CFL limit", "tab:blue"),
                                ("dt_b", "interface-speed limit", "tab:orange"),
                                ("dt_structure", "structure limit", "tab:green")):
                if key in h and np.isfinite(h[key]).any():
                    ax.plot(tt, np.where(np.isfinite(h[key]), h[key], np.nan), color=c, lw=0.8,
                            alpha=0.8, label=lab)
            lim = np.array(h.get("limiter", [""] * len(t)))
            common = [n for n in set(lim) if n and np.sum(lim == n) > 0.5 * len(lim)]
            markers = iter("osD^vP*X")
            for name in sorted(set(lim) - {""}, key=lambda n: -np.sum(lim == n)):
                sel = lim == name
                if name in common:
                    continue  # the title says it; a marker on most steps would only clutter
                ax.plot(tt[sel], h["dt"][sel], ls="none", marker=next(markers, "o"), ms=4,
                        mfc="none", label=f"set by {name} ({sel.sum()})", zorder=4)
            top, shown = np.nanmax(h["dt"]), []
            for key in ("dt_fluid", "dt_b", "dt_structure"):
                if key in h:
                    shown += list(h[key][np.isfinite(h[key])])
            # limits far above dt (e.g. a structure at rest) would squash the dt taken: cut at 300x
            top = min(max([1.1 * top] + [1.3 * v for v in shown]), 300 * top)
            bottom = np.nanmin(h["dt"][h["dt"] > 0])
            if top / bottom > 20:
                ax.set_yscale("log")
                ax.set_ylim(bottom / 1.5, top)
                ax.yaxis.set_minor_formatter(ticker.LogFormatterSciNotation(
                    labelOnlyBase=False, minor_thresholds=(2, 0.5)))
                ax.tick_params(axis="y", which="minor", labelsize=8)
            else:
                ax.set_ylim(0, 1.15 * top)
            ax.set_ylabel("dt" + (" (s)" if units.si else ""))
            ax.set_xlabel(units.t_label())
            ax.set_title("time step" + (f" (mostly set by {common[0]})" if common else ""),
                         fontsize=10)
        elif kind == "energy":
            sel = coupled if coupled is not None else np.ones(len(t), bool)
            for key, lab, ls in (("kinetic", "kinetic", "-"), ("strain", "strain", "-"),
                                 ("membrane", "membrane", ":"), ("bending", "bending", ":"),
                                 ("external_work", "work done by the fluid", "--")):
                if key in energy_keys:
                    ax.plot(tt[sel], h[key][sel], lw=1.3, ls=ls, label=lab)
            ax.set_ylabel("energy" + (" (J/m)" if units.si else ""))
            ax.set_title("structure energies", fontsize=10)
        elif kind == "force":
            sel = coupled if coupled is not None else np.ones(len(t), bool)
            for key, lab, c in (("fx", "along x (drag for a flow along x)", "tab:blue"),
                                ("fy", "along y (lift)", "tab:orange")):
                if key in h:
                    ax.plot(tt[sel], h[key][sel], lw=1.3, color=c, label=lab)
            ax.set_ylabel("force" + (" (N/m)" if units.si else ""))
            ax.set_title("force of the flow on the structure", fontsize=10)
        elif kind == "speed":
            sel = coupled if coupled is not None else np.ones(len(t), bool)
            ax.plot(tt[sel], h["max_speed"][sel], color="tab:red", lw=1.3)
            ax.set_ylabel("max |v$_S$|" + (" (m/s)" if units.si else ""))
            ax.set_title("max interface speed", fontsize=10)
        elif kind == "deflection":
            scale, unit = (1e3, " (mm)") if units.si else (1.0, "")
            ax.plot(units.t(td), dx * scale, color="tab:purple", marker="o", ms=3, lw=1.3,
                    label="x $-$ x$_0$")
            if big_y > 0.05 * big_x:  # a transverse membrane, or a rod that also slides
                ax.plot(units.t(td), dy * scale, color="tab:brown", marker="s", ms=3, lw=1.0,
                        ls="--", label="y $-$ y$_0$")
            else:
                ax.set_ylabel("x $-$ x$_0$" + unit)
            if not ax.get_ylabel():
                ax.set_ylabel("displacement" + unit)
            ax.set_title(f"mid-point deflection ({which})", fontsize=10)
        if t_hold > 0 and kind == "dt":
            ax.axvline(units.t(t_hold), color="grey", ls="--", lw=0.8)
            ax.text(units.t(t_hold), 1.0, "release ", transform=ax.get_xaxis_transform(),
                    va="top", ha="right", fontsize=8, color="grey")
        if kind != "dt" and len(span) == 2 and span[1] > span[0]:
            pad = 0.02 * (span[1] - span[0])
            ax.set_xlim(span[0] - pad, span[1] + pad)
        ax.grid(True, alpha=0.3)
        if len(ax.get_legend_handles_labels()[0]) > 1 or kind == "dt":
            ax.legend(fontsize=8, loc="best", framealpha=0.8)
    if coupled_axes:
        for ax in coupled_axes[:-1]:
            ax.tick_params(labelbottom=False)
        label = units.t_label()
        if t_hold > 0:
            label += f",  coupled phase (released at t = {units.t_text(t_hold)})"
        coupled_axes[-1].set_xlabel(label)
    fig.suptitle(os.path.basename(os.path.abspath(run)), fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


# --------------------------------------------------------------------------------------- main
def plot_plate_profiles(run, snap, path):
    """The plate's horizontal pressure profiles (the paper's Figures 6 to 8) from the last
    snapshot: one cell above the leading edge, through the plate at mid-height and one cell below
    the trailing edge, with the exact windward and leeward plateaus from summary.json. Returns
    False when the run is not a plate run (no "plate" in summary.json, or no rod in the file)."""
    try:
        with open(os.path.join(run, "summary.json")) as f:
            plate = json.load(f).get("plate")
    except (OSError, ValueError):
        return False
    if not plate:
        return False
    with h5py.File(snap.path, "r") as f:
        if "rod/points" not in f:
            return False
        rod = f["rod/points"][()]
        x, y, p = f["grid/x"][()], f["grid/y"][()], f["fields/p"][()]
    xc, yc = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    h = y[1] - y[0]
    p_inf = free_stream(snap, "p")
    (x_le, y_le), (x_te, y_te) = rod[0], rod[-1]
    rows = (("one cell above the leading edge", y_le + h),
            ("through the plate", 0.5 * (y_le + y_te)),
            ("one cell below the trailing edge", y_te - h))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), layout="constrained")
    for ax, (title, yr) in zip(axes, rows):
        j = int(np.clip(np.searchsorted(yc, yr), 0, len(yc) - 1))
        ax.plot(xc, p[j] / p_inf, color="black", marker="+", ms=4, lw=1, label="ghost fluid")
        for key, lab, c in (("p_windward_exact", "exact windward", "tab:red"),
                            ("p_leeward_exact", "exact leeward", "tab:blue")):
            ax.axhline(plate[key], color=c, ls="--", lw=1, label=lab)
        ax.axhline(1.0, color="grey", ls=":", lw=1, label="free stream")
        ax.set_title(f"{title} (y = {yc[j]:.4f})", fontsize=10)
        ax.set_xlabel("x")
        ax.set_ylabel("p / p_inf")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"plate at {plate['alpha_deg']:.1f} deg, Mach {plate['mach']:.2f}: lift "
                 f"{plate['lift']:.5f} (exact {plate['lift_exact']:.5f}, "
                 f"{plate['lift_error_percent']:+.2f} %)", fontsize=11)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def parse_args(argv):
    p = argparse.ArgumentParser(prog="plot_run.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", metavar="RUN_DIR", help="a coupled run's output folder")
    p.add_argument("--out", metavar="DIR", help="where the pictures go (default RUN_DIR/plots)")
    p.add_argument("--times", metavar="t1,t2,...",
                   help="plot only the snapshots nearest these times (the fluid's clock)")
    p.add_argument("--field", choices=sorted(FIELDS), default="p", help="what to contour (p)")
    p.add_argument("--gif", action="store_true", help="also an animation over all snapshots")
    p.add_argument("--p-inf", type=float, metavar="P",
                   help="the reference pressure (default: the upstream column of the first "
                        "snapshot)")
    p.add_argument("--window", metavar="x0,x1,y0,y1", help="show only this part of the domain")
    p.add_argument("--no-fields", action="store_true", help="no contour pictures")
    p.add_argument("--no-history", action="store_true", help="no history.png")
    p.add_argument("--prefix", metavar="NAME", help="file name prefix of the field pictures "
                   "(default: pressure, density or mach)")
    p.add_argument("--release-clock", action="store_true",
                   help="name the field pictures by the time after the release, in ms")
    a = p.parse_args(argv)

    def floats(text, what, n=None):
        try:
            v = [float(s) for s in text.split(",") if s.strip()]
        except ValueError:
            p.error(f"{what} takes comma-separated numbers, got '{text}'")
        if not v or (n is not None and len(v) != n) or not all(map(math.isfinite, v)):
            p.error(f"{what} takes {n or 'some'} comma-separated numbers, got '{text}'")
        return v

    a.times = floats(a.times, "--times") if a.times is not None else None
    a.window = floats(a.window, "--window", 4) if a.window is not None else None
    if a.window and (a.window[1] <= a.window[0] or a.window[3] <= a.window[2]):
        p.error("--window wants x0 < x1 and y0 < y1")
    if a.p_inf is not None and not (a.p_inf > 0 and math.isfinite(a.p_inf)):
        p.error("--p-inf must be a positive number")
    if a.prefix is not None and not re.fullmatch(r"[A-Za-z0-9_.-]+", a.prefix):
        p.error(f"--prefix takes a plain file name part (letters, digits, _ . -), got '{a.prefix}'")
    return a


def run(argv):
    a = parse_args(argv)
    rd = a.run
    if os.path.exists(rd) and not os.path.isdir(rd):
        raise UserError(f"'{rd}' is a file; give the run's output folder, the one holding "
                        "fields_NNNNNN.h5 and history.csv")
    if not os.path.isdir(rd):
        raise UserError(f"no folder '{rd}': a coupled run writes one "
                        "(bash deploy/launch.sh CASE.textproto --out DIR; docs/running.md)")
    out = a.out or os.path.join(rd, "plots")

    def target(name):  # the output folder is made at the first picture, not for a failed run
        try:
            os.makedirs(out, exist_ok=True)
        except OSError as e:
            raise UserError(f"cannot create the output folder '{out}': {e.strerror}")
        return os.path.join(out, name)

    problems, written = [], []
    want_fields = not a.no_fields or a.gif
    snaps = []
    if want_fields or not a.no_history:
        if h5py is None:
            raise UserError("h5py is missing: apt-get install python3-h5py")
        snaps = find_snapshots(rd)
    if not snaps and want_fields:
        problems.append(f"no snapshot fields_NNNNNN.h5 in {rd}: the fluid service writes one per "
                        "output (output.interval in the case), through the coordinator")
    try:  # read even with --no-history: it says when the structure was released
        history = read_history(rd)
    except OSError as e:
        raise UserError(f"cannot read {os.path.join(rd, 'history.csv')}: {e.strerror}")
    if history is None and not a.no_history:
        problems.append(f"no {os.path.join(rd, 'history.csv')}: the coordinator writes it "
                        "(one line per step) - was this folder written by fluid_run alone?")
    t_hold = hold_time(history)

    dataset, prefix, label, normalised = FIELDS[a.field]
    prefix = a.prefix or prefix
    ref = None
    if snaps:
        if a.field == "p" and a.p_inf is not None:
            p_inf = a.p_inf
        else:
            p_inf = free_stream(snaps[0], "p")
        ref = p_inf if a.field == "p" else (free_stream(snaps[0], dataset) if normalised else 1.0)
        units = Units(p_inf, max(s.time for s in snaps))
    else:
        tmax = np.nanmax(history["time"]) + t_hold if history and "time" in history else 1.0
        # no snapshot to take p_inf from: --p-inf, or guess SI from a short clock
        units = Units(a.p_inf if a.p_inf else (1e5 if tmax < 0.1 else 1.0), tmax)

    if snaps and want_fields:
        plotter = FieldPlotter(rd, snaps, a.field, ref, units, t_hold, a.window)
        chosen = nearest(snaps, a.times) if a.times else snaps
        gif_ok = False
        if a.gif:
            try:
                importlib.import_module("PIL")  # the PillowWriter's image library
                gif_ok = True
            except ImportError:
                note("the GIF needs Pillow, which is not installed: apt-get install python3-pil "
                     "(GIF skipped)")
        plotter.set_levels(snaps if gif_ok else chosen)
        if normalised:
            note(f"{dataset}_inf = {ref:.6g} (" +
                 ("--p-inf" if a.field == "p" and a.p_inf else
                  f"upstream column of {os.path.basename(snaps[0].path)}") + ")")
        if not a.no_fields:
            taken = set()
            for s in chosen:
                if a.release_clock:  # milliseconds after the release, e.g. flexible_t+2.80ms
                    name = f"{1e3 * (s.time - t_hold):+.2f}ms"
                    name = name if name not in taken else time_name(s.time, taken)
                else:
                    name = time_name(s.time, taken)
                taken.add(name)
                path = target(f"{prefix}_t{name}.png")
                plotter.png(s, path)
                written.append(path)
        if gif_ok:
            path = target(f"{prefix}.gif")
            plotter.gif(path)
            written.append(path)
        if read_structure(rd, snaps[0].index) is None:
            note(f"no out_{snaps[0].index:05d}.structure.csv with x,y columns: the structure is "
                 "not drawn")

    if snaps and not a.no_fields:
        path = os.path.join(out, "plate_profiles.png")
        if plot_plate_profiles(rd, snaps[-1], target("plate_profiles.png")):
            written.append(path)

    if history is not None and not a.no_history:
        path = target("history.png")
        if plot_history(rd, history, units, t_hold, path):
            written.append(path)
        else:
            problems.append(f"{os.path.join(rd, 'history.csv')} has no column to plot")

    for w in written:
        print(w)
    for msg in problems:
        print(f"{PROG}: error: {msg}", file=sys.stderr)
    return 2 if problems else 0


def main(argv=None):
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except UserError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
