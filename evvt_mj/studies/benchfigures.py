# evvt_mj.studies.benchfigures: the seven figures of `evvt reproduce bench` (Sec. 5-7).
"""The seven figures of the bench report (:func:`evvt_mj.studies.benchreport.reproduce`).

:func:`figures` draws them from the report's results with :mod:`evvt_mj.render.figures`
(imported when called): Table 6 side by side; the identified plants of eq. (44) against
(56) and the preset's own model; the OCC designs against the printed (42) and (59);
Figs. 11-13 (square wave, trajectory, sinusoids); the oil study of Sec. 7.4.
"""

from __future__ import annotations

import control as ct
import numpy as np

from ..params.presets import bench
from ..physics import analytic
from .benchdata import RISE_TIMES_S, gevvt_56

__all__ = ["figures"]


def figures(out, r, t6_res, traj_res, oil_steps, fit42, fit59, ids, unit, formats=("png",), *, w):
    """Draw the seven figures with :mod:`evvt_mj.render.figures`; returns figure key -> file name
    (of the first format).  ``w`` [rad/s]: the Bode grid of the identified-plant figure."""
    from ..render import figures as F

    def paths(stem):
        return [out / f"{stem}.{ext}" for ext in formats]

    names = {"table6": F.table6(r["table6"], paths("table6")).name}

    # identified vs (56) and the preset
    own = (analytic.plant(bench()) * unit)(1j * w)
    c_own = F.bode_curve("bench preset, (40) structure", w, own, role="preset")
    c56 = F.bode_curve("(56), paper (bench)", w, gevvt_56()(1j * w), role="paper")
    c56["phase_deg"] -= 360.0 * np.round((c56["phase_deg"][-1] - c_own["phase_deg"][-1]) / 360.0)
    curves = [c56, c_own]  # (56) on the preset's branch at 100 rad/s
    for e, col in zip(ids[:2], F.SERIES_COLORS):
        for f, ls in zip(e["fits"], ("-", ":", "-.")):
            G = ct.tf(f["plant"]["num"], f["plant"]["den"])
            curves.append(
                F.bode_curve(
                    f"identified, {int(e['rpm'])} rpm, {f['n_markov']} Markov (5 ms)",
                    w,
                    G(1j * w),
                    color=col,
                    ls=ls,
                )
            )
    names["identified"] = F.bode_comparison(
        [{"curves": curves}],
        "Eqs. (44), (56): identified 4th-order plants (Table 5 "
        "experiment, bench preset) vs (56) and the preset's own model",
        paths("identified_vs_56"),
        mag_label="magnitude [dB re 1\ncrank deg per bench unit]",
        legend="below",
        size=(F.DOUBLE_COLUMN, 4.6),
    ).name

    # OCC designs vs (42), (59)
    panels = []
    for fit, lab, what in (
        (fit42, "(42)", "plant (40), weights (41)"),
        (fit59, "(59)", "plant (56), weights (58)"),
    ):
        panels.append(
            {
                "title": f"{lab}, {what}: max diff {fit.max_mag_db:.2f} dB, "
                f"{fit.max_phase_deg:.2f} deg",
                "curves": [
                    {
                        "label": f"printed {lab}",
                        "w": fit.omega,
                        "mag_db": fit.target_mag_db,
                        "phase_deg": fit.target_phase_deg,
                        "role": "paper",
                    },
                    {
                        "label": f"designed here, ybar {fit.ybar:.4g}",
                        "w": fit.omega,
                        "mag_db": fit.mag_db,
                        "phase_deg": fit.phase_deg,
                        "controller": "OCC",
                    },
                ],
            }
        )
    names["occ"] = F.bode_comparison(
        panels,
        "Eqs. (42), (59): OCC K(s) designed by controllers.occ vs printed "
        "((42) in deg/s per crank deg, (59) in bench units per crank deg)",
        paths("occ_vs_42_59"),
        mag_label="magnitude of K [dB]",
    ).name

    # Figs. 11-13
    for kind, stem, title in (
        ("square", "fig11", "Fig. 11: 0.5 Hz square wave, 10 deg about 20 deg (bench preset)"),
        ("trajectory", "fig12", "Fig. 12: 20 deg advance in three engine cycles (bench preset)"),
    ):
        panels = []
        for rpm in (1000, 1500):
            runs = [x for x in traj_res if x["kind"] == kind and x["rpm"] == rpm]
            rms = ", ".join(f"{x['controller']} {x['rms_error_deg']:.2f}" for x in runs)
            panels.append({"title": f"{rpm} rpm\nRMS error [deg]: {rms}", "runs": runs})
        names[kind] = F.tracking_grid(panels, title, paths(stem)).name
    panels = [
        {
            "title": f"{f:g} Hz, {rpm} rpm",
            "runs": [
                {"controller": x["controller"], "rpm": x["rpm"], **x["trace"]}
                for x in t6_res
                if x["rpm"] == rpm and x["freq_hz"] == f and "trace" in x
            ],
        }
        for rpm in (1000, 1500)
        for f in (0.2, 1.0)
    ]
    names["sine"] = F.tracking_grid(
        panels,
        "Fig. 13: sinusoidal responses, 10 deg about 20 deg, last period (bench preset)",
        paths("fig13"),
        relative_time=True,
        panel_height=2.0,
    ).name

    # oil: steps at 25 C and the sweep
    names["oil"] = F.oil_study(
        oil_steps, r["oil"]["sweep"], paths("oil"), paper_rise_s=RISE_TIMES_S
    ).name
    return names
