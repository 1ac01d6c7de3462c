# evvt_mj.studies.reproduce_all: every study of the paper into one folder, with an index.
"""``evvt reproduce all``: the simulation study (Sec. 4) into ``DIR/sim-study``, the
bench study (Sec. 5-7) into ``DIR/bench``, the drivetrain beyond the paper (belt,
backlash, mesh stiffness and losses; its quick form) into ``DIR/drivetrain``, an
animation of the default closed-loop run
into ``DIR/animation.mp4`` (skipped with a note where nothing can render offscreen), and
``DIR/index.md`` linking the reports, their headline numbers, figures and the
animation (relative links, so the folder can be moved or published as it is).
"""

from __future__ import annotations

import importlib
import math
import os
from pathlib import Path
from urllib.parse import quote

from ..fileio import atomic_write

__all__ = ["reproduce_all", "index_markdown", "showcase_run", "ANIMATION"]

#: The animation of ``DIR/animation.mp4``: ``evvt simulate``'s default run (OCC (42) +
#: feedforward, the Sec. 4 transition, 1500 rpm, paper preset, MuJoCo) continued to
#: 1 s so the held phase after the transition shows, rendered in the ring's frame beside
#: its phase plot, 5 times slower than real time.
SHOWCASE_S = 1.0
ANIMATION = {"width": 640, "height": 480, "fps": 30.0, "slowmo": 5.0, "frame": "ring", "plot": True}


def showcase_run():
    """(trajectory, params) of the animated run (see :data:`ANIMATION`)."""
    import controllers

    from ..params.presets import paper
    from ..sim.closedloop import run_closed_loop
    from ..sim.references import transition

    p = paper()
    run = run_closed_loop(
        controllers.make("occ", ff_tau_s=0.0), transition(), p, rpm=1500.0, duration_s=SHOWCASE_S
    )
    return run.trajectory, p


def _animate(path: Path, log, progress) -> dict:
    """Render :func:`showcase_run` to ``path``; on failure, a note instead of raising."""
    try:
        animation = importlib.import_module("evvt_mj.render.animation")
        traj, p = showcase_run()
        res = animation.animate(traj, path, params=p, progress=progress, **ANIMATION)
    except Exception as e:  # rendering unavailable must not sink the studies
        note = f"{type(e).__name__}: {e}" if not isinstance(e, RuntimeError) else str(e)
        note = " ".join(note.split())
        log(f"animation: skipped ({note})")
        return {"path": None, "skipped": note}
    log(
        f"animation: wrote {res.path}: {res.frames} frames, "
        f"{res.render_ms_per_frame:.1f} ms per frame (render), {res.total_s:.1f} s in total"
    )
    return {
        "path": str(res.path),
        "frames": int(res.frames),
        "render_ms_per_frame": float(res.render_ms_per_frame),
        "total_s": float(res.total_s),
    }


def reproduce_all(out_dir, log=print, progress=None, animation: bool = True) -> dict:
    """Run both studies and the animation into ``out_dir`` and write ``index.md``.

    Parameters
    ----------
    out_dir : path
        Output folder (created): ``sim-study/``, ``bench/``, ``animation.mp4``,
        ``index.md``.
    log : callable
        Progress lines (passed to the studies).
    progress : callable, optional
        ``progress(done, total)`` for the animation's frames.
    animation : bool
        Render the animation (False: skip it, noted in the index).

    Returns
    -------
    dict
        ``sim_study`` and ``bench`` (the studies' results), ``animation`` (path, frames
        and timings, or ``skipped`` with the reason) and ``index`` (the index path).
    """
    from . import benchreport, drivetrain, simstudy

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sim = simstudy.reproduce(out / "sim-study", plant="mujoco", log=log)
    bench = benchreport.reproduce(out / "bench", log=log)
    drive = drivetrain.reproduce(out / "drivetrain", log=log, quick=True)
    anim = (
        _animate(out / "animation.mp4", log, progress)
        if animation
        else {"path": None, "skipped": "not requested"}
    )
    text = index_markdown(out, sim, bench, anim, drive)
    index = atomic_write(out / "index.md", lambda f: f.write(text))
    return {
        "sim_study": sim,
        "bench": bench,
        "drivetrain": drive,
        "animation": anim,
        "index": str(index),
    }


def _link(out: Path, target, label: str | None = None) -> str:
    rel = Path(os.path.relpath(Path(target), out)).as_posix()
    return f"[{label or rel}]({quote(rel)})"


def _num(v) -> str:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return f"{v:.4g}"


def _drivetrain_section(out: Path, drive: dict) -> list[str]:
    """Headlines of the drivetrain study: Table 6's 1 Hz peak at 1000 rpm behind the belts,
    the PD column with the meshes' play (numbers only from the rows)."""
    dd = out / "drivetrain"
    L = [
        "## Beyond the paper: belt, backlash, mesh stiffness and losses",
        "",
        f"Report: {_link(out, dd / 'report.md')}; results: {_link(out, dd / 'results.json')}"
        + (
            " (quick form: Table 6 at 1 Hz only; `evvt reproduce drivetrain` runs it whole)."
            if drive.get("quick")
            else "."
        ),
        "",
    ]
    rows = []
    at1 = [
        r
        for r in drive.get("table6") or []
        if "failed" not in r
        and r.get("rpm") == 1000
        and r.get("freq_hz") == 1.0
        and r.get("stiffness") is not None
    ]
    if at1:
        best = max(at1, key=lambda r: r["mag"])
        rows.append(
            (
                f"Table 6 at 1000 rpm, 1 Hz: largest magnitude behind a belt [-] (paper "
                f"{best['paper_mag']:g})",
                f"{_num(best['mag'])} ({best['controller']}, {best['stiffness']:g} N m/rad)",
            )
        )
    mesh = [r for r in drive.get("tables23_meshes") or [] if "failed" not in r]
    rigid = next((r for r in mesh if not r.get("overrides")), None)
    if rigid:
        rows.append(
            (
                "Tables 2-3, PD column: RMS difference to the paper, paper's meshes [crank deg]",
                _num(rigid["rms_pd_deg"]),
            )
        )
        plays = [
            r for r in mesh if r.get("overrides") and "gears__mesh_stiffness" not in r["overrides"]
        ]
        if plays:
            best = min(plays, key=lambda r: r["rms_pd_deg"])
            rows.append(
                (
                    f"Tables 2-3, PD column: the best with a play [crank deg] ({best['variant']}; "
                    "worst cycle-4 error then, crank deg)",
                    f"{_num(best['rms_pd_deg'])} ({_num(best['pd_cycle4_max_deg'])})",
                )
            )
    if rows:
        L += ["| headline | value |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows] + [""]
    return L


def index_markdown(out_dir, sim: dict, bench: dict, anim: dict, drive: dict | None = None) -> str:
    """The text of ``index.md`` for the results of the two studies and the animation.

    Parameters
    ----------
    out_dir : path
        The folder that holds ``sim-study/``, ``bench/`` and the animation (links are
        relative to it).
    sim : dict
        :func:`evvt_mj.studies.simstudy.reproduce`'s results: ``rms_difference_deg`` with
        ``table2`` and ``table3`` [crank deg], ``figures`` (file names; default
        fig6.png, fig7.png).
    bench : dict
        :func:`evvt_mj.studies.benchreport.reproduce`'s results: ``summary`` (key -> number,
        shown by its :func:`~evvt_mj.studies.benchsummary.summary_label`) and ``figures``
        (key -> file name).
    anim : dict
        ``path`` (or None) and ``frames`` ..., or ``skipped`` with the reason.
    drive : dict, optional
        :func:`evvt_mj.studies.drivetrain.reproduce`'s results (``table6``,
        ``tables23_meshes`` rows); None: no such section.
    """
    out = Path(out_dir)
    sd, bd = out / "sim-study", out / "bench"
    L = [
        "# EVVT model: reproduction of Ren & Zhu (ASME JDSMC 2014)",
        "",
        "Written by `evvt reproduce all`.  Every link is relative to this folder.",
        "",
    ]

    L += [
        "## Simulation study (Sec. 4, Tables 2-3, Figs. 6-7)",
        "",
        f"Report: {_link(out, sd / 'report.md')}; results: {_link(out, sd / 'results.json')}.",
        "",
    ]
    rms = sim.get("rms_difference_deg", {})
    L += ["| headline | value |", "|---|---|"]
    for key, label in (
        ("table2", "RMS difference to the paper's Table 2 [crank deg]"),
        ("table3", "RMS difference to the paper's Table 3 [crank deg]"),
    ):
        if key in rms:
            L.append(f"| {label} | {_num(rms[key])} |")
    L.append("")
    figs = sim.get("figures") or ["fig6.png", "fig7.png"]
    if isinstance(figs, dict):
        figs = list(figs.values())
    L.append("Figures: " + ", ".join(_link(out, sd / f, Path(f).stem) for f in figs) + ".")
    L.append("")

    from .benchsummary import FIGURE_LABELS, headline

    L += [
        "## Bench study (Sec. 5-7, Tables 5-6, Figs. 11-13, 15)",
        "",
        f"Report: {_link(out, bd / 'report.md')}; results: {_link(out, bd / 'results.json')}.",
        "",
    ]
    summary = bench.get("summary", {})
    if summary:
        L += ["| headline | value |", "|---|---|"]
        L += [f"| {label} | {value} |" for label, value in headline(summary)]
        L.append("")
    bfigs = bench.get("figures") or {}
    if bfigs:
        L.append(
            "Figures: "
            + ", ".join(
                _link(out, bd / f, FIGURE_LABELS.get(name, Path(f).stem))
                for name, f in bfigs.items()
            )
            + "."
        )
        L.append("")

    if drive is not None:
        L += _drivetrain_section(out, drive)

    L += ["## Animation", ""]
    if anim.get("path"):
        extra = ""
        if "frames" in anim:
            extra = (
                f": {anim['frames']} frames, {anim['render_ms_per_frame']:.1f} ms per "
                f"frame to render"
            )
        L.append(
            f"{_link(out, anim['path'])}{extra}.  The default `evvt simulate` run (OCC (42) "
            "with feedforward, the Sec. 4 40 deg retard at 1500 rpm, paper preset, MuJoCo), "
            f"{_num(SHOWCASE_S)} s of it, "
            f"in the ring's frame, {_num(ANIMATION['slowmo'])} times slower than real time."
        )
    else:
        L.append(
            f"Skipped: {anim.get('skipped', 'not rendered')}.  Render it where OpenGL "
            "works with `evvt animate --out animation.mp4 --slowmo 5`."
        )
    L.append("")
    return "\n".join(L)
