"""history.png: stacked time series of a run (docs/plots.md, "history.png")."""
import math
import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import ticker

from .common import note, structure_points


def deflection(run, t_hold):
    """Times (fluid clock), the middle point's x and y minus their first values, and which point,
    from the structure files (the rod's nodes; any file with x and y columns)."""
    ts, dx, dy, first, which = [], [], [], None, ""
    for index in run.structure_indices():
        rod = structure_points(run, index)
        if rod is None:
            continue
        out, pts = rod
        k = len(pts) // 2
        if first is None:
            first = pts[k]
            which = f"{'node' if 'theta' in out else 'point'} {k} of 0..{len(pts) - 1}"
        ts.append(out.time + t_hold if math.isfinite(out.time) else math.nan)
        dx.append(pts[k, 0] - first[0])
        dy.append(pts[k, 1] - first[1])
    return np.array(ts), np.array(dx), np.array(dy), which


class Series:
    """What the panels draw: the history on one clock (the fluid's: coupled steps shifted by the
    hold) and the structure's mid-point deflection."""

    def __init__(self, run, history, units, t_hold):
        self.h, self.units, self.t_hold = history or {}, units, t_hold
        t, phase = self.h.get("time"), self.h.get("phase")
        if t is not None and phase is not None:
            t = np.where(np.array(phase) == "coupled", t + t_hold, t)
        self.t = t
        self.coupled = (np.array(phase) == "coupled") if phase is not None else None
        self.tt = units.t(t) if t is not None else None
        self.td, self.dx, self.dy, self.which = deflection(run, t_hold)
        self.big_x = np.nanmax(np.abs(self.dx), initial=0.0)
        self.big_y = np.nanmax(np.abs(self.dy), initial=0.0)

    def nonzero(self, key):
        return key in self.h and np.nanmax(np.abs(self.h[key]), initial=0.0) > 0

    def energy_keys(self):
        return [k for k in ("kinetic", "strain", "membrane", "bending", "external_work")
                if self.nonzero(k)]

    def panels(self):
        """The panels with something to show, in order."""
        s, out = self, []
        if s.t is not None and "dt" in s.h and np.isfinite(s.h["dt"]).any():
            out.append("dt")
        if s.t is not None and (s.nonzero("fx") or s.nonzero("fy")):
            out.append("force")
        if s.t is not None and s.energy_keys():
            out.append("energy")
        if s.t is not None and "max_speed" in s.h and np.nanmax(s.h["max_speed"], initial=0.0) > 0:
            out.append("speed")
        if s.td.size >= 2 and max(s.big_x, s.big_y) > 0:
            out.append("deflection")
        return out

    def coupled_steps(self):
        return self.coupled if self.coupled is not None else np.ones(len(self.t), bool)


def dt_panel(ax, s):
    h, tt, units = s.h, s.tt, s.units
    ax.plot(tt, h["dt"], color="black", lw=1.2, label="dt taken", zorder=3)
    for key, lab, c in (("dt_fluid", "fluid CFL limit", "tab:blue"),
                        ("dt_b", "interface-speed limit", "tab:orange"),
                        ("dt_structure", "structure limit", "tab:green")):
        if key in h and np.isfinite(h[key]).any():
            ax.plot(tt, np.where(np.isfinite(h[key]), h[key], np.nan), color=c, lw=0.8,
                    alpha=0.8, label=lab)
    lim = np.array(h.get("limiter", [""] * len(s.t)))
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
    ax.set_title("time step" + (f" (mostly set by {common[0]})" if common else ""), fontsize=10)
    if s.t_hold > 0:
        ax.axvline(units.t(s.t_hold), color="grey", ls="--", lw=0.8)
        ax.text(units.t(s.t_hold), 1.0, "release ", transform=ax.get_xaxis_transform(),
                va="top", ha="right", fontsize=8, color="grey")


def energy_panel(ax, s):
    sel, keys = s.coupled_steps(), s.energy_keys()
    for key, lab, ls in (("kinetic", "kinetic", "-"), ("strain", "strain", "-"),
                         ("membrane", "membrane", ":"), ("bending", "bending", ":"),
                         ("external_work", "work done by the fluid", "--")):
        if key in keys:
            ax.plot(s.tt[sel], s.h[key][sel], lw=1.3, ls=ls, label=lab)
    ax.set_ylabel("energy" + (" (J/m)" if s.units.si else ""))
    ax.set_title("structure energies", fontsize=10)


def force_panel(ax, s):
    sel = s.coupled_steps()
    for key, lab, c in (("fx", "along x (drag for a flow along x)", "tab:blue"),
                        ("fy", "along y (lift)", "tab:orange")):
        if key in s.h:
            ax.plot(s.tt[sel], s.h[key][sel], lw=1.3, color=c, label=lab)
    ax.set_ylabel("force" + (" (N/m)" if s.units.si else ""))
    ax.set_title("force of the flow on the structure", fontsize=10)


def speed_panel(ax, s):
    sel = s.coupled_steps()
    ax.plot(s.tt[sel], s.h["max_speed"][sel], color="tab:red", lw=1.3)
    ax.set_ylabel("max |v$_S$|" + (" (m/s)" if s.units.si else ""))
    ax.set_title("max interface speed", fontsize=10)


def deflection_panel(ax, s):
    scale, unit = (1e3, " (mm)") if s.units.si else (1.0, "")
    td = s.units.t(s.td)
    ax.plot(td, s.dx * scale, color="tab:purple", marker="o", ms=3, lw=1.3, label="x $-$ x$_0$")
    if s.big_y > 0.05 * s.big_x:  # a transverse membrane, or a rod that also slides
        ax.plot(td, s.dy * scale, color="tab:brown", marker="s", ms=3, lw=1.0, ls="--",
                label="y $-$ y$_0$")
    else:
        ax.set_ylabel("x $-$ x$_0$" + unit)
    if not ax.get_ylabel():
        ax.set_ylabel("displacement" + unit)
    ax.set_title(f"mid-point deflection ({s.which})", fontsize=10)


PANELS = {"dt": dt_panel, "force": force_panel, "energy": energy_panel, "speed": speed_panel,
          "deflection": deflection_panel}
NAMES = (("force", "force"), ("energies", "energy"), ("interface speed", "speed"),
         ("mid-point deflection", "deflection"))


def plot_history(run, history, units, t_hold, path):
    """Writes history.png to `path`; False when there is no panel to draw."""
    s = Series(run, history, units, t_hold)
    panels = s.panels()
    skipped = [what for what, kind in NAMES if kind not in panels]
    if skipped and panels:
        note(f"history.png: no {', '.join(skipped)} panel (no data, or zero throughout: "
             "a structure at rest, or no rod node files)")
    if not panels:
        return False

    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.3 * len(panels) + 0.8),
                             layout="constrained", squeeze=False)
    axes = axes[:, 0]
    # The structure's panels cover the coupled phase only (during a hold nothing moves), so they
    # share their own time axis; the dt panel shows the whole run, the hold included.
    coupled_axes = [ax for ax, k in zip(axes, panels) if k != "dt"]
    for ax in coupled_axes[1:]:
        ax.sharex(coupled_axes[0])
    span = []
    if s.tt is not None and s.coupled is not None and s.coupled.any():
        span = [units.t(t_hold), np.nanmax(s.tt[s.coupled])]
    elif s.td.size:
        span = [np.nanmin(units.t(s.td)), np.nanmax(units.t(s.td))]
    for ax, kind in zip(axes, panels):
        PANELS[kind](ax, s)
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
    fig.suptitle(os.path.basename(os.path.abspath(run.path)), fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
