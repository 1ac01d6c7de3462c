# evvt_mj.studies.meshstudy: what the meshes' play, stiffness and losses change.
"""The gear meshes beyond the paper's rigid, lossless, play-free set (part of
``evvt reproduce drivetrain``; :mod:`evvt_mj.studies.drivetrain` runs it and writes the
report).

* **Tables 2-3 with backlash and mesh stiffness** (:func:`tables23_mesh_rows`): the
  Sec. 4 transitions (paper preset, every cell) with each of :data:`MESH_VARIANTS`;
  per variant, the RMS difference of each column to the paper's and the PD column's
  worst fourth-cycle error (where a play shows as a standing offset).
* **The oil study with mesh losses** (:func:`oil_loss_rows`): Sec. 7.4's step (bench
  preset, OCC (59), 1500 rpm, 25 C) with SAE 5W-20 and SAE 30 at mesh efficiencies
  :data:`EFFICIENCIES`: does a lossy mesh move the rise times the paper prints?  And the
  bench preset's oil calibration redone with lossy meshes (:func:`oil_loss_calibration`):
  do mesh losses account for part of its large oil drag multiplier?
"""

from __future__ import annotations

import numpy as np

from ..params.presets import bench, paper
from ..physics import meshes
from ..sim.health import SimulationError
from . import simstudy
from .benchdata import RISE_TIMES_S

__all__ = [
    "MESH_VARIANTS",
    "EFFICIENCIES",
    "CALIBRATION_EFFICIENCY",
    "tables23_mesh_rows",
    "oil_loss_rows",
    "oil_loss_calibration",
    "report_lines",
]

#: (label, overrides) of the Tables 2-3 runs: no play (the paper's), plays of 0.05-0.5 mm
#: per mesh (automotive gears of module 1.5: 0.03-0.2 mm), steel-like mesh stiffness
#: (1.1e8 N/m for 8 mm of face, ISO 6336) with and without play.  The elastic meshes
#: need dt below their fastest mode (evvt_mj.physics.meshes.mesh_max_timestep: 3.9e-6 s).
_ELASTIC = {"gears__mesh_stiffness": 1e8, "gears__mesh_damping": 100.0, "solver__timestep": 2.5e-6}
MESH_VARIANTS = (
    ("rigid, no play", {}),
    ("play 0.05 mm", {"gears__backlash": 5e-5}),
    ("play 0.1 mm", {"gears__backlash": 1e-4}),
    ("play 0.2 mm", {"gears__backlash": 2e-4}),
    ("play 0.3 mm", {"gears__backlash": 3e-4}),
    ("play 0.5 mm", {"gears__backlash": 5e-4}),
    ("1e8 N/m, no play", _ELASTIC),
    ("1e8 N/m, play 0.1 mm", {**_ELASTIC, "gears__backlash": 1e-4}),
)
#: Mesh efficiencies of the oil study [-] (spur meshes: 0.97-0.995).
EFFICIENCIES = (1.0, 0.99, 0.97, 0.95)
#: Mesh efficiency of the re-done oil calibration [-].
CALIBRATION_EFFICIENCY = 0.97


def tables23_mesh_rows(variants=MESH_VARIANTS, log=print) -> list[dict]:
    """Per variant: the RMS difference [crank deg] of each Tables 2-3 column to the
    paper's (``rms_<controller>_deg``) and over all cells, and the PD column's largest
    |error| at the end of the fourth cycle (``pd_cycle4_max_deg``) against the paper's."""
    rows = []
    paper4 = max(abs(simstudy.PAPER[c]["pd"][3]) for c in simstudy.CELLS)
    for label, kw in variants:
        head = {"variant": label, "overrides": dict(kw)}
        try:
            ours = simstudy.run_cells(base=paper(**kw))
        except SimulationError as e:  # recorded, and said in the report
            rows.append({**head, "failed": " ".join(str(e).split())})
            log(f"Tables 2-3, {label}: FAILED ({e})")
            continue
        mode = meshes.mesh_fastest_mode(paper(**kw))
        row = {
            **head,
            "rms_all_deg": simstudy.rms_difference(ours),
            # the meshes' fastest mode [Hz] (None: rigid flanks)
            "mesh_mode_hz": None if mode is None else mode / (2 * np.pi),
            "pd_cycle4_max_deg": float(
                max(abs(np.asarray(ours[c + ("pd",)])[3]) for c in simstudy.CELLS)
            ),
            "paper_pd_cycle4_max_deg": float(paper4),
        }
        for c in simstudy.CONTROLLERS:
            row[f"rms_{c}_deg"] = simstudy.rms_difference(ours, controllers=(c,))
        rows.append(row)
        log(
            f"Tables 2-3, {label}: RMS difference {row['rms_all_deg']:.2f} deg "
            f"(PD {row['rms_pd_deg']:.2f})"
        )
    return rows


def oil_loss_rows(efficiencies=EFFICIENCIES, grades=("5W-20", "SAE 30"), log=print) -> list[dict]:
    """Sec. 7.4's step with each oil grade (25 C) at each mesh efficiency: rise time [s]
    (NaN: no 90 % within the run) against the paper's."""
    from .oilstudy import step_test

    rows = []
    for eta in efficiencies:
        for grade in grades:
            p = bench().replace(
                oil__grade=grade, oil__temperature_c=25.0, gears__mesh_efficiency=eta
            )
            head = {"efficiency": eta, "grade": grade, "paper_rise_s": RISE_TIMES_S.get(grade)}
            try:
                r = step_test(p)
            except SimulationError as e:
                rows.append({**head, "failed": " ".join(str(e).split())})
                log(f"oil with losses, eta {eta:g}, {grade}: FAILED ({e})")
                continue
            rows.append({**head, "rise_s": float(r.rise_s), "final_deg": float(r.final_deg)})
            log(f"oil with losses, eta {eta:g}, {grade}: rise {r.rise_s:.3f} s")
    return rows


def oil_loss_calibration(efficiency: float = CALIBRATION_EFFICIENCY, log=print) -> dict:
    """The bench preset's oil calibration (:func:`evvt_mj.studies.oilstudy.calibrate`: the
    drag multiplier and the voltage limit fitted to Sec. 7.4's two rise times) with meshes
    of ``efficiency`` [-], beside the preset's own (lossless) values.  The voltage bracket
    is widened to 1.3 x the hold voltage (the losses need more voltage to rise)."""
    from ..params.presets import BENCH_DRAG_SCALE, BENCH_VOLTAGE_LIMIT
    from .oilstudy import calibrate, hold_voltage

    p = bench(gears__mesh_efficiency=efficiency)
    hold = hold_voltage(p)
    head = {
        "efficiency": efficiency,
        "lossless_drag_scale": BENCH_DRAG_SCALE,
        "lossless_voltage_limit": BENCH_VOLTAGE_LIMIT,
    }
    try:
        r = calibrate(base=p, voltage_bracket=(hold, 1.3 * hold))
    except (SimulationError, ValueError) as e:
        log(f"oil calibration with eta {efficiency:g}: FAILED ({e})")
        return {**head, "failed": " ".join(str(e).split())}
    log(
        f"oil calibration with eta {efficiency:g}: drag {r['drag_scale']:.4g}, limit "
        f"{r['voltage_limit']:.5g} V"
    )
    return {**head, **r}


def _fmt(x, spec):
    return "-" if x is None else format(x, spec)


def report_lines(t23: list[dict], oil: list[dict], cal: dict | None = None) -> list[str]:
    """The report's sections on the meshes (numbers only from the rows)."""
    cols = simstudy.CONTROLLERS
    lines = [
        "## Tables 2-3 with backlash and mesh stiffness (paper preset, Sec. 4 transitions)",
        "",
        "| meshes | RMS all [crank deg] | "
        + " | ".join(f"RMS {c}" for c in cols)
        + " | PD worst cycle-4 error [crank deg] |",
        "|---|---|" + "---|" * len(cols) + "---|",
    ]
    for r in t23:
        if "failed" in r:
            lines.append(f"| {r['variant']} | FAILED: {r['failed']} |" + " |" * (len(cols) + 1))
            continue
        lines.append(
            f"| {r['variant']} | {r['rms_all_deg']:.2f} | "
            + " | ".join(f"{r[f'rms_{c}_deg']:.2f}" for c in cols)
            + f" | {r['pd_cycle4_max_deg']:.2f} |"
        )
    ok = [r for r in t23 if "failed" not in r]
    rigid = next((r for r in ok if not r["overrides"]), None)
    plays = [
        r
        for r in ok
        if "gears__backlash" in r["overrides"] and "gears__mesh_stiffness" not in r["overrides"]
    ]
    if rigid and plays:
        plays = sorted(plays, key=lambda r: r["overrides"]["gears__backlash"])
        r0 = rigid["rms_pd_deg"]
        nearer = [r for r in plays if r["rms_pd_deg"] < r0]
        # the cycle-4 offset against the sun's play 2 b / rs in phase [crank deg]
        frac = [
            r["pd_cycle4_max_deg"] / (2 * np.degrees(meshes.backlash_play(paper(**r["overrides"]))))
            for r in plays
        ]
        lines += [
            "",
            f"- The PD column's RMS difference to the paper is {r0:.2f} crank deg with the "
            "paper's meshes and "
            + ", ".join(f"{r['rms_pd_deg']:.2f} with {r['variant']}" for r in plays)
            + ": "
            + (
                "only "
                + ", ".join(r["variant"] for r in nearer)
                + (" brings" if len(nearer) == 1 else " bring")
                + " it nearer the paper (by at most "
                f"{r0 - min(r['rms_pd_deg'] for r in nearer):.2f})"
                if nearer
                else "no play brings it nearer the paper"
            )
            + ".  The fourth cycle then stands "
            + ", ".join(f"{r['pd_cycle4_max_deg']:.2f}" for r in plays)
            + " deg off at worst, "
            + "-".join(dict.fromkeys((f"{min(frac):.2f}", f"{max(frac):.2f}")))
            + " of the play's width (the "
            f"paper's: {rigid['paper_pd_cycle4_max_deg']:.1f}; rigid "
            f"{rigid['pd_cycle4_max_deg']:.2f}): the cycle-end reading catches the sun "
            "where the cam torque's last reversal left it in the play, a standing offset "
            "the paper does not show.",
        ]
    stiff = [
        r
        for r in ok
        if "gears__mesh_stiffness" in r["overrides"] and "gears__backlash" not in r["overrides"]
    ]
    if rigid and stiff:
        s = stiff[0]
        lines.append(
            f"- Steel-like mesh stiffness ({s['variant']}) changes the PD column's "
            f"RMS by {s['rms_pd_deg'] - rigid['rms_pd_deg']:+.3f} crank deg: the "
            f"meshes' fastest mode ({s['mesh_mode_hz'] / 1e3:.0f} kHz) is far above "
            "the loop's bandwidth (a few Hz) and its 4-16 samples per engine cycle."
        )
    lines += [
        "",
        "## The oil study with mesh losses (bench preset, Sec. 7.4 step, 25 C)",
        "",
        "| mesh efficiency | oil | rise [s] | paper [s] |",
        "|---|---|---|---|",
    ]
    for r in oil:
        if "failed" in r:
            lines.append(f"| {r['efficiency']:g} | {r['grade']} | FAILED: {r['failed']} | |")
            continue
        lines.append(
            f"| {r['efficiency']:g} | {r['grade']} | {r['rise_s']:.3f} | "
            f"{_fmt(r['paper_rise_s'], 'g')} |"
        )
    ok = {(r["efficiency"], r["grade"]): r["rise_s"] for r in oil if "failed" not in r}
    grades = sorted({g for _, g in ok})
    etas = sorted({e for e, _ in ok}, reverse=True)
    if 1.0 in etas and len(etas) > 1 and len(grades) == 2:
        lossy = etas[-1]
        g1, g2 = ("5W-20", "SAE 30") if set(grades) == {"5W-20", "SAE 30"} else grades
        if all((e, g) in ok for e in (1.0, lossy) for g in (g1, g2)):
            lines += [
                "",
                f"- Mesh losses slow the step: at efficiency {lossy:g} the {g1} rise is "
                f"{ok[(lossy, g1)]:.3f} s ({ok[(1.0, g1)]:.3f} lossless) and the {g2} rise "
                f"{ok[(lossy, g2)]:.3f} s ({ok[(1.0, g2)]:.3f}); the ratio {g2} / {g1} "
                f"falls from {ok[(1.0, g2)] / ok[(1.0, g1)]:.2f} to "
                f"{ok[(lossy, g2)] / ok[(lossy, g1)]:.2f} (the loss does not depend on "
                "the oil).  The bench preset's drag multiplier and voltage limit were "
                "fitted to the two rise times with lossless meshes: whatever the bench "
                "loses in its meshes, the fit put into the oil films and the drive.",
            ]
    if cal is not None and "failed" in cal:
        lines += [
            "",
            f"- The oil calibration with mesh efficiency {cal['efficiency']:g} failed: "
            f"{cal['failed']}",
        ]
    elif cal is not None:
        rs = cal["rise_s"]
        lines += [
            "",
            f"- Re-fitted with mesh efficiency {cal['efficiency']:g}, the two rise times "
            f"({', '.join(f'{g} {t:.3f} s' for g, t in rs.items())}) need an oil drag "
            f"multiplier of {cal['drag_scale']:.1f} (lossless: {cal['lossless_drag_scale']:.1f}) "
            f"and a voltage limit of {cal['voltage_limit']:.4f} V "
            f"({cal['lossless_voltage_limit']:.4f}): the losses, the same for both oils, "
            "narrow the two rises' ratio, so the fit needs more viscous drag, not less.  "
            "Mesh losses do not account for the large drag multiplier.",
        ]
    return lines
