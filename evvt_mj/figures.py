# evvt_mj.figures: the project's matplotlib figures (headless, Agg).
"""Figures drawn one way for every study: axes with units, the paper's figure or
equation number in the title, written atomically (PNG, or SVG/PDF by extension)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .fileio import atomic_write  # noqa: E402

__all__ = ["save", "phase_tracking"]


def save(fig, path) -> Path:
    """Write ``fig`` to ``path`` (format from the extension), atomically, and close it."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    out = atomic_write(path, lambda f: fig.savefig(f, format=fmt, dpi=150,
                                                   bbox_inches="tight"), binary=True)
    plt.close(fig)
    return out


def phase_tracking(runs: dict, title: str, path, show_measured: bool = False) -> Path:
    """Cam phase vs time of several closed-loop runs against their common reference
    (Figs. 6-7, 12), with the carrier speed command minus ring speed below.

    ``runs`` maps a label to an :class:`evvt_mj.closedloop.ClosedLoopRun`."""
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.0, 5.2), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 1.4]})
    first = next(iter(runs.values()))
    tr = first.trajectory
    t0 = first.meta["reference"]["start_cycle"] * 120.0 / first.meta["rpm"]
    ax.plot((tr.t_s - t0) * 1e3, tr.reference_deg, "k--", lw=1.2, label="reference")
    for label, run in runs.items():
        r = run.trajectory
        line, = ax.plot((r.t_s - t0) * 1e3, r.phase_deg, lw=1.4, label=label)
        if show_measured:
            ax.step((r.t_s - t0) * 1e3, r.measured_deg, where="post", lw=0.7,
                    color=line.get_color(), alpha=0.6)
        bx.step((r.t_s - t0) * 1e3, r.command_deg_s - np.degrees(r.ring_speed_rad_s),
                where="post", lw=1.0, color=line.get_color())
    for k in range(len(first.cycle_ends)):
        ax.axvline((first.cycle_ends[k, 0] - t0) * 1e3, color="0.8", lw=0.8, zorder=0)
    ax.set_ylabel("cam phase [crank deg]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    bx.set_xlabel("time from the start of the transition [ms]")
    bx.set_ylabel("command - ring\n[deg/s]")
    bx.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, path)
