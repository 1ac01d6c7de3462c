# evvt_mj.cli.design_occ: `evvt design-occ`, OCC synthesis on (40), (56) or the identified plant.
"""``evvt design-occ``: :func:`controllers.occ.occ_design` on the plant and weights of
:mod:`evvt_mj.studies.occstudy` (or on the identified plant of Table 5), compared with the
paper's (42) or (59).  Exit status 1 if the design does not converge (the JSON is still
written)."""

from __future__ import annotations

import math
import sys

from ..sim.health import SimulationError
from ._common import PARAMS_HELP, fmt_root, int_range, params_from_args, positive_float
from ._outputs import FIGURE_FORMATS, Outputs, RunFailed

__all__ = ["PLANT_LABELS", "add_parser", "run"]

PLANT_LABELS = {
    "paper": "plant (40), weights (41)",
    "bench": "plant (56), weights (58)",
    "identified": "the identified plant (44), weights (58)",
}


def add_parser(add) -> None:
    d = add(
        "design-occ",
        "OCC design for (40), (56) or the identified plant",
        description="Design an output covariance constraint controller "
        "(controllers.occ.occ_design; process noise at the plant input) and "
        "compare it with the paper's (42) (plant (40), weights (41)) or (59) "
        "(plant (56), weights (58)), printing the design; --json and --plot also write "
        "it.  Exit status 1 if the design does not converge or the plant cannot be "
        "designed for (the JSON is still written for a design that did not converge).",
    )
    d.add_argument(
        "--plant",
        choices=("paper", "bench", "identified"),
        default="paper",
        help="paper = (40) [deg/s -> crank deg]; bench = (56) [bench unit -> crank "
        "deg]; identified = G(s) of (44) from the Table 5 experiment on the bench "
        "preset, MuJoCo (default paper)",
    )
    d.add_argument(
        "--wp",
        type=positive_float,
        help="process noise intensity Wp [(input unit)^2 s] (default 2 (41) for "
        "paper, 1 (58) otherwise)",
    )
    d.add_argument(
        "--v",
        type=positive_float,
        help="measurement noise intensity V [crank deg^2 s] (default 0.01, (41)/(58))",
    )
    d.add_argument(
        "--r", type=positive_float, help="control weight R [(input unit)^-2] (default 1, (41)/(58))"
    )
    d.add_argument(
        "--ybar",
        type=positive_float,
        help="output variance bound [crank deg^2] (default: the bound whose design "
        "best reproduces (42) for paper, (59) for bench/identified; about 5.03 "
        "and 306)",
    )
    d.add_argument(
        "--rpm",
        type=positive_float,
        help="identified only: engine speed of the experiment [rpm] (default 1500)",
    )
    d.add_argument(
        "--prbs-order",
        type=int_range(6, 13),
        metavar="N",
        help="identified only: inverse PRBS order, 6-13 [-] (default 13 = Table 5)",
    )
    d.add_argument(
        "--params",
        metavar="FILE",
        help="identified only: the experiment's parameters instead of the bench "
        "preset; " + PARAMS_HELP,
    )
    d.add_argument(
        "--json", metavar="PATH", help="also write the design (status, q, Y, U, K(s), state space)"
    )
    d.add_argument(
        "--plot",
        metavar="PATH",
        help="Bode of the designed vs the printed controller, 0.1-1000 rad/s",
    )
    d.add_argument("--quiet", action="store_true", help="no progress lines (identified)")
    d.set_defaults(func=run)


def _identified_plant(a):
    """(plant ready for the design, identification doc) from the Table 5 experiment, or
    (None, None) after printing a divergence."""
    from ..analysis.lti import describe_tf
    from ..ident.experiment import SAMPLE_S, design_plant
    from .identify import identify_with_progress

    rpm = 1500.0 if a.rpm is None else a.rpm
    order = 13 if a.prbs_order is None else a.prbs_order
    p, preset = params_from_args(a, "bench")
    try:
        ident, settings = identify_with_progress(p, preset, "mujoco", rpm, 4, None, order, a.quiet)
    except (SimulationError, FloatingPointError) as e:
        raise RunFailed(f"the identification experiment failed: {e}") from None
    plant, dropped, d_drop = design_plant(ident.plant, math.pi / SAMPLE_S)
    print(
        f"identified plant: the feedthrough D = {d_drop:.4g} crank deg per bench unit "
        "of the continuous (Tustin) model"
        + (
            f" and its mode(s) beyond the {math.pi / SAMPLE_S:.0f} rad/s Nyquist "
            f"frequency ({', '.join(fmt_root((m.real, m.imag)) for m in dropped)} rad/s)"
            if dropped
            else ""
        )
        + (" are" if dropped else " is")
        + " dropped: occ_design needs a strictly "
        "proper plant"
    )
    if a.params:
        settings["params_file"] = str(a.params)
    doc = {
        "settings": settings,
        "plant": describe_tf(ident.plant),
        "feedthrough_dropped": d_drop,
        "modes_dropped": dropped,
        "auto_order": ident.auto_order,
        "residual_ratio": ident.residual_ratio,
    }
    return plant, doc


def run(a) -> int:
    import numpy as np

    from controllers.occ import occ_design

    from ..analysis.lti import clean_tf, describe_tf
    from ..studies import occstudy as S

    for opt, val in (("--rpm", a.rpm), ("--prbs-order", a.prbs_order), ("--params", a.params)):
        if val is not None and a.plant != "identified":
            raise ValueError(
                f"{opt} {val if isinstance(val, str) else format(val, 'g')}: only "
                "with --plant identified"
            )
    weights = dict(S.PAPER_WEIGHTS if a.plant == "paper" else S.BENCH_WEIGHTS)
    for key, val in (("Wp", a.wp), ("V", a.v), ("R", a.r)):
        if val is not None:
            weights[key] = val
    outs = Outputs()
    outs.add("--json", a.json)
    outs.add("--plot", a.plot, formats=FIGURE_FORMATS)
    outs.check()
    ident_doc = None
    if a.plant == "paper":
        plant, target, target_name = S.paper_plant_40(), S.paper_target_tf(), "(42)"
        fit = S.paper_occ_fit if a.ybar is None else None
    else:
        target, target_name = S.bench_target_tf(), "(59)"
        fit = S.bench_occ_fit if a.ybar is None else None
        if a.plant == "bench":
            plant = S.bench_plant_56()
        else:
            plant, ident_doc = _identified_plant(a)
    ybar, ybar_source = a.ybar, "--ybar"
    if ybar is None:
        ybar = fit().ybar
        ybar_source = (
            f"the bound whose design best reproduces {target_name} (evvt_mj.studies.occstudy)"
        )
    try:
        res = occ_design(
            plant,
            ybar,
            weights["Wp"],
            weights["V"],
            weights["R"],
            exponent=S.OCC_EXPONENT,
            tol=S.OCC_TOL,
        )
    except ValueError as e:  # the plant, not an option: the run failed
        hint = (
            "try the Table 5 experiment's full PRBS (--prbs-order 13, the default) or "
            "another --rpm: a short experiment identifies too short an impulse response"
            if a.plant == "identified"
            else "try the default weights and bound"
        )
        raise RunFailed(f"no OCC design on {PLANT_LABELS[a.plant]}: {e}; {hint}") from None
    unit_in = "deg/s" if a.plant == "paper" else "bench unit"
    K = describe_tf(clean_tf(res.controller_tf))
    print(
        f"OCC design on {PLANT_LABELS[a.plant]}: Wp = {weights['Wp']:g}, V = {weights['V']:g}, "
        f"R = {weights['R']:g}, ybar = {ybar:.6g} crank deg^2 ({ybar_source})"
    )
    if res.converged:
        print(f"status: {res.status} ({res.message})")
    print(f"iterations: {res.iterations}, q = {float(res.q[0]):.6g}")
    print(
        f"Y = {float(res.Y[0]):.6g} crank deg^2 (ybar {ybar:.6g}), "
        f"U = {float(np.asarray(res.U)[0, 0]):.6g} ({unit_in})^2"
    )
    head = f"K(s) [{unit_in} per crank deg]: "
    print(f"{head}num = [{', '.join(f'{c:.6g}' for c in K['num'])}]")
    print(f"{'':{len(head)}s}den = [{', '.join(f'{c:.6g}' for c in K['den'])}]")
    doc = {
        "command": "design-occ",
        "plant": a.plant,
        "plant_label": PLANT_LABELS[a.plant],
        "plant_tf": describe_tf(clean_tf(plant)),
        "weights": weights,
        "ybar": ybar,
        "ybar_source": ybar_source,
        "status": res.status,
        "converged": res.converged,
        "message": res.message,
        "iterations": res.iterations,
        "q": res.q,
        "Y": res.Y,
        "U": res.U,
        "J": res.J,
        "exponent": S.OCC_EXPONENT,
        "tol": S.OCC_TOL,
        "controller": K,
        "controller_ss": {
            "A": np.asarray(res.controller_ss.A),
            "B": np.asarray(res.controller_ss.B),
            "C": np.asarray(res.controller_ss.C),
            "D": np.asarray(res.controller_ss.D),
        },
        "target": target_name,
        "max_mag_db": None,
        "max_phase_deg": None,
        "units": {
            "plant_tf": f"crank deg per {unit_in}",
            "controller": f"{unit_in} per crank deg "
            "(error r - y -> command), descending powers of s",
            "Wp": f"({unit_in})^2 s",
            "V": "crank deg^2 s",
            "R": "-",
            "ybar, Y": "crank deg^2",
            "U": f"({unit_in})^2",
            "max_mag_db": f"dB, over {S.FIT_OMEGA[0]:g}-{S.FIT_OMEGA[-1]:g} rad/s",
            "max_phase_deg": "deg",
        },
    }
    if ident_doc is not None:
        doc["identification"] = ident_doc
    if res.converged and np.any(np.asarray(K["num"]) != 0):
        db, deg = S.bode_difference(res.controller_tf, target)
        doc["max_mag_db"], doc["max_phase_deg"] = db, deg
        print(
            f"largest difference to {target_name} over {S.FIT_OMEGA[0]:g}-{S.FIT_OMEGA[-1]:g} "
            f"rad/s: {db:.3g} dB, {deg:.3g} deg"
        )
    writers = {}
    if a.json:
        from ..fileio import write_json

        writers["--json"] = lambda tmp: write_json(tmp, doc)
    if a.plot and res.converged:
        from ..render import figures

        writers["--plot"] = lambda tmp: figures.bode_models(
            {"designed": res.controller_tf, f"printed {target_name}": target},
            S.FIT_OMEGA,
            f"OCC K(s) on {PLANT_LABELS[a.plant]} vs {target_name}",
            tmp,
            f"{unit_in} per crank deg",
        )
    outs.write(writers)
    if not res.converged:
        hint = (
            f"a larger --ybar (the output variance bound, crank deg^2; {ybar:.6g} was "
            "given) or the default"
            if res.status == "infeasible"
            else "the default weights and bound"
        )
        print(
            f"evvt design-occ: {res.status}: {res.message}; try {hint}"
            + ("; no --plot drawn" if a.plot else ""),
            file=sys.stderr,
        )
        return 1
    return 0
