"""The flexible case's pictures: flexible_history.png, and the frames at the paper's times."""
import math
import os

from ..plot import cli as plot_cli  # first: it selects matplotlib's file-only backend
import matplotlib.pyplot as plt  # noqa: E402

from . import PAPER, PROG, THETA_FRONT  # noqa: E402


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
    """The pressure at the release and at the paper's times, through thinfsi.plot, into
    RUN_DIR/plots/flexible_t+T.png (and flexible.gif)."""
    t_hold = rep["t_hold_s"]
    times = ",".join(f"{t_hold + 1e-3 * t:.6f}" for t in [0.0] + PAPER["frames_ms"])
    if window is None:
        xs0 = rep["held"]["shock_x_m"]
        x0 = max(0.0, (xs0 if math.isfinite(xs0) else 1.0) - 0.3)
        yc = rep["_series"]["rods"][0]["y"]
        ym = 0.5 * (yc[0] + yc[-1])
        window = f"{x0:.2f},{rep['_series']['x_rod'] + 1.2:.2f},{ym - 1.3:.2f},{ym + 1.3:.2f}"
    out = os.path.join(run.path, "plots")
    args = [run.path, "--out", out, "--times", times, "--window", window, "--no-history",
            "--prefix", "flexible", "--release-clock"] + (["--gif"] if gif else [])
    command = "python3 -m thinfsi.plot " + " ".join(args)
    print(f"{PROG}: frames: {command}")
    status = plot_cli.main(args)
    return {"command": command, "dir": out, "status": status, "window": window}
