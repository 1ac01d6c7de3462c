# evvt_mj.cli.identify: `evvt identify`, the Table 5 identification and G(s) of eq. (44).
"""``evvt identify --rpm N``: :func:`evvt_mj.ident.experiment.identify_at` on a preset,
its poles printed beside the preset's analytic plant and eq. (56)."""

from __future__ import annotations

from ..sim.health import SimulationError
from ._common import (
    PARAMS_HELP,
    as_option,
    fmt_root,
    int_range,
    params_from_args,
    positive_float,
    positive_int,
)
from ._outputs import FIGURE_FORMATS, Outputs, RunFailed

__all__ = ["add_parser", "run", "identify_with_progress"]


def add_parser(add) -> None:
    i = add(
        "identify",
        "Table 5 closed-loop identification and G(s) of (44)",
        description="Run the closed-loop identification experiment of Table 5 "
        "(Sec. 6-7.1: K = 0.07 bench unit/deg, inverse PRBS (45)-(51) of 10 crank "
        "deg about 20 deg, 5 ms input samples, 4-slot sensor) and identify the "
        "plant by q-Markov COVER and eq. (44); compare its poles with the preset's "
        "analytic plant and with eq. (56).",
    )
    i.add_argument(
        "--rpm",
        type=positive_float,
        required=True,
        help="engine speed [rpm]; one engine cycle must be a whole number of 5 ms "
        "samples (Table 5: 1000, 1500)",
    )
    i.add_argument(
        "--preset",
        choices=("bench", "paper"),
        help="parameter set (default: the --params file's preset, else bench, Sec. 5-7)",
    )
    i.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    i.add_argument(
        "--plant",
        choices=("mujoco", "analytic"),
        default="mujoco",
        help="MuJoCo model or the analytic twin (default mujoco)",
    )
    i.add_argument(
        "--order",
        type=positive_int,
        default=4,
        help="model order of H and G [-] (default 4, Table 5)",
    )
    i.add_argument(
        "--markov",
        type=int_range(2, 100000),
        metavar="N",
        help="Markov parameters counted at the output rate [-] (default 100 = Table 5; "
        "lowered for PRBS orders too short for 100)",
    )
    i.add_argument(
        "--prbs-order",
        type=int_range(6, 13),
        default=13,
        metavar="N",
        help="inverse PRBS order, 6-13 [-] (default 13 = Table 5, 81.9 s; 9 = 5.1 s)",
    )
    i.add_argument("--json", metavar="PATH", help="write models, singular values and settings")
    i.add_argument(
        "--plot",
        metavar="PATH",
        help="Bode of identified vs preset vs (56), 0.1-100 rad/s (PNG/SVG/PDF)",
    )
    i.add_argument("--quiet", action="store_true", help="no progress lines or spinner")
    i.set_defaults(func=run)


def identify_with_progress(
    params, preset: str, plant: str, rpm: float, order: int, markov, prbs_order: int, quiet: bool
):
    """:func:`evvt_mj.ident.experiment.identify_at` with a progress line and a spinner on a
    terminal (unless ``quiet``); library errors reworded for the options.

    Returns (Identified, settings dict with ``wall_s``)."""
    import time

    from ..ident.experiment import ID_KP, check_rpm, identify_at, markov_output_count, prbs_length_s
    from ..progress import Bar

    try:
        check_rpm(rpm)
    except ValueError as e:
        raise as_option(e, "rpm", "--rpm") from None
    try:
        nmo, lowered = markov_output_count(markov, prbs_order, rpm, params.sensor.slots)
    except ValueError as e:
        raise as_option(e, "n_markov_output", "--markov") from None
    prbs_s = prbs_length_s(prbs_order)
    if not quiet:
        note = f", {nmo} Markov parameters (lowered from 100 for the short PRBS)" if lowered else ""
        print(
            f"running the {prbs_s:.1f} s experiment at {rpm:g} rpm (Table 5: inverse PRBS "
            f"order {prbs_order}, K = {ID_KP} bench unit/deg, {preset} preset, {plant}{note}) ...",
            flush=True,
        )
    t0 = time.perf_counter()
    with Bar(f"identify: {prbs_s:.1f} s experiment at {rpm:g} rpm", quiet=quiet):
        ident, settings = identify_at(
            params,
            rpm,
            plant=plant,
            order=order,
            n_markov_output=markov,
            prbs_order=prbs_order,
            preset=preset,
        )
    settings["wall_s"] = time.perf_counter() - t0
    if not quiet:
        print(f"done in {settings['wall_s']:.0f} s", flush=True)
    return ident, settings


def run(a) -> int:
    import numpy as np

    from controllers.units import DEG_S_PER_BENCH_UNIT

    from ..analysis.lti import d2c_tustin, describe_tf
    from ..physics import analytic
    from ..studies.benchdata import gevvt_56

    outs = Outputs()
    outs.add("--json", a.json)
    outs.add("--plot", a.plot, formats=FIGURE_FORMATS)
    outs.check()
    p, preset = params_from_args(a, "bench")
    try:
        ident, settings = identify_with_progress(
            p, preset, a.plant, a.rpm, a.order, a.markov, a.prbs_order, a.quiet
        )
    except (SimulationError, FloatingPointError) as e:
        raise RunFailed(f"the identification experiment failed: {e}") from None
    if a.params:
        settings["params_file"] = str(a.params)
    own = analytic.plant(p) * DEG_S_PER_BENCH_UNIT
    own_label = f"preset {preset}" + (" + --params" if a.params else "")
    models = {
        "identified": describe_tf(ident.plant),
        own_label: describe_tf(own),
        "eq. (56)": describe_tf(gevvt_56()),
    }
    print(
        f"plant G(s) [crank deg per bench unit, 1 unit = {DEG_S_PER_BENCH_UNIT:g} deg/s "
        f"carrier speed]: identified by eq. (44) at order {a.order}; the preset's analytic "
        "plant (the form of (40)) in bench units; the bench's (56)"
    )
    cols = list(models)
    print("poles [rad/s]  " + "".join(f"{c:>24s}" for c in cols))
    rows = max(len(m["poles"]) for m in models.values())
    for i in range(rows):
        cells = [
            (fmt_root(models[c]["poles"][i]) if i < len(models[c]["poles"]) else "") for c in cols
        ]
        print(" " * 15 + "".join(f"{x:>24s}" for x in cells))
    sv = np.asarray(ident.singular_values, dtype=float)
    print(f"auto order (largest gap of the singular values; Table 5 uses 4): {ident.auto_order}")
    print(
        "singular values: "
        + ", ".join(f"{v:.4g}" for v in sv[:8])
        + (" ..." if len(sv) > 8 else "")
    )
    print(f"residual ratio ||y - H u|| / ||y||: {ident.residual_ratio:.4g}")
    print(
        f"Markov parameters: {settings['markov_output']} at the output rate "
        f"({ident.n_markov} at 5 ms); {settings['n_outputs']} output samples"
    )
    writers = {}
    if a.json:
        doc = {
            "command": "identify",
            "settings": settings,
            "identified": models["identified"],
            "preset_plant": models[own_label],
            "eq56": models["eq. (56)"],
            "closed_loop": describe_tf(d2c_tustin(ident.closed_loop)),
            "auto_order": ident.auto_order,
            "singular_values": sv,
            "residual_ratio": ident.residual_ratio,
            "n_markov": ident.n_markov,
            "units": {
                "identified, preset_plant, eq56": "crank deg per bench unit "
                f"(1 unit = {DEG_S_PER_BENCH_UNIT} deg/s (carrier speed)), continuous "
                "time, coefficients in descending powers of s",
                "closed_loop": "H, reference -> measured phase [crank deg / crank deg], "
                "continuous by the inverse bilinear map",
                "poles, zeros": "[real, imag] rad/s",
                "dc_gain": "null = infinite (integrator)",
                "rpm": "engine rpm",
                "kp": "bench unit per crank deg",
                "amplitude_deg, centre_deg": "crank deg",
                "*_s": "s",
                "unit_deg_s": "deg/s per bench unit",
                "singular_values": "of the Markov-parameter Hankel matrix [-]",
            },
        }
        from ..fileio import write_json

        writers["--json"] = lambda tmp: write_json(tmp, doc)
    if a.plot:
        from ..render import figures

        omega = np.logspace(-1.0, 2.0, 300)
        writers["--plot"] = lambda tmp: figures.bode_models(
            {
                "identified (44)": ident.plant,
                f"{own_label} (analytic)": own,
                "eq. (56)": gevvt_56(),
            },
            omega,
            f"plant G(s), Table 5 identification at {a.rpm:g} rpm ({preset}, {a.plant})",
            tmp,
            "crank deg per bench unit",
        )
    outs.write(writers)
    return 0
