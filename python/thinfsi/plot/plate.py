"""plate_profiles.png: the rigid plate's horizontal pressure profiles (docs/plots.md)."""
import matplotlib.pyplot as plt
import numpy as np

from ..run import RunError
from .common import free_stream


def plot_plate_profiles(run, snap, path):
    """The plate's horizontal pressure profiles (the paper's Figures 6 to 8) from the snapshot
    `snap`: one cell above the leading edge, through the plate at mid-height and one cell below
    the trailing edge, with the exact windward and leeward plateaus from summary.json. Returns
    False when the run is not a plate run (no "plate" in summary.json, or no rod in the file)."""
    try:
        plate = (run.summary or {}).get("plate")
    except RunError:
        return False
    if not plate:
        return False
    rod = snap.rod_points()
    if rod is None:
        return False
    xc, yc, p = snap.xc, snap.yc, snap.field("p")
    h = snap.yf[1] - snap.yf[0]
    p_inf = free_stream(snap, "p")
    y_le, y_te = rod[0][1], rod[-1][1]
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
