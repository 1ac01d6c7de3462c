# evvt_mj.cli.linearize: `evvt linearize`, the MuJoCo model's own u -> phase linearisation vs eq. (40).
"""``evvt linearize --rpm N``: :func:`evvt_mj.ident.linearize.linearize` on a preset (cam
load off, held phase), compared with eq. (40) of the same parameters discretised with
the same zero-order hold (:func:`evvt_mj.ident.linearize.compare_with_plant`).  Exit
status 1 if the comparison misses its bar (0.5 dB, 3 deg over 0.1-300 rad/s)."""

from __future__ import annotations

import sys

from ..sim.health import SimulationError
from ._common import PARAMS_HELP, as_option, fmt_root, params_from_args, positive_float
from ._outputs import FIGURE_FORMATS, Outputs, RunFailed

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    c = add(
        "linearize",
        "the MuJoCo model's own linearisation u -> phase vs (40)",
        description="Linearise the MuJoCo model (cam load off, phase and engine speed "
        "held) from the carrier speed command u [deg/s], held over one control period, "
        "to the cam phase [crank deg] by central finite differences of its step map "
        "(joint angles and speeds and the governor's integral, filter and error "
        "states); reduce it, and compare it with eq. (40) of the same parameters "
        "discretised with the same zero-order hold over 0.1-300 rad/s (bar 0.5 dB, "
        "3 deg; exit status 1 if missed).",
    )
    c.add_argument(
        "--rpm",
        type=positive_float,
        default=1500.0,
        help="engine speed held [rpm] (ring at half crank speed)",
    )
    c.add_argument(
        "--phase",
        type=float,
        metavar="DEG",
        help="cam phase held [crank deg], at least 1 crank deg inside the phasing "
        "range 0..45 (default mid-range, 22.5)",
    )
    c.add_argument(
        "--period",
        type=positive_float,
        default=5e-3,
        metavar="S",
        help="zero-order-hold period of u = the model's dt [s], a whole number of "
        "physics steps (the controllers' period)",
    )
    c.add_argument(
        "--preset",
        choices=("paper", "bench"),
        help="parameter set (default: the --params file's preset, else paper); "
        "compared with its own analytic plant in the form of (40)",
    )
    c.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    c.add_argument(
        "--json",
        metavar="PATH",
        help="write A, B, C, D, dt [s], poles, integrator gain, comparison, units",
    )
    c.add_argument(
        "--plot",
        metavar="PATH",
        help="Bode of the linearisation vs (40) discretised, 0.1-300 rad/s (PNG/SVG/PDF)",
    )
    c.set_defaults(func=run)


def _roots(z):
    return [fmt_root((complex(v).real, complex(v).imag)) for v in z]


def run(a) -> int:
    import numpy as np

    from ..ident.linearize import compare_with_plant, linearize

    outs = Outputs()
    outs.add("--json", a.json)
    outs.add("--plot", a.plot, formats=FIGURE_FORMATS)
    outs.check()
    p, preset = params_from_args(a)
    try:
        lin = linearize(p, a.rpm, a.phase, a.period, preset=preset)
    except ValueError as e:
        text = str(e)
        for name, flag in (("rpm", "--rpm"), ("phase_deg", "--phase"), ("period_s", "--period")):
            if text.startswith(f"{name} = "):
                raise as_option(e, name, flag) from None
        raise
    except SimulationError as e:
        raise RunFailed(f"the linearisation's runs failed: {e}") from None
    c = compare_with_plant(lin)
    zi, gain = lin.integrator
    src = preset + (" + --params" if a.params else "")
    print(
        f"linearisation of the MuJoCo model ({src} preset, cam load off) at {a.rpm:g} rpm, "
        f"phase {lin.phase_deg:.4g} crank deg: u [deg/s] held over {lin.period_s * 1e3:g} ms "
        f"({lin.physics_steps} physics steps of {lin.timestep_s:g} s) -> phase [crank deg]"
    )
    print(
        f"states: {lin.full.nstates} (joint angles and speeds, governor integral, filter, "
        f"error, held command, the speeds of the step before); reduced: {lin.reduced.nstates}"
    )
    print(
        f"against (40) discretised (zoh, {lin.period_s:g} s) over "
        f"{c.omega[0]:g}-{c.omega[-1]:g} rad/s: max {c.max_db:.3g} dB (at {c.at_db:.3g} rad/s), "
        f"max {c.max_deg:.3g} deg (at {c.at_deg:.3g} rad/s); bar {c.bar_db:g} dB, "
        f"{c.bar_deg:g} deg: {'pass' if c.passes else 'FAIL'}"
    )
    print(
        f"integrator: pole z = {zi.real:.9f}, gain lim (z-1) H(z)/T = {gain:.6g} crank deg/s "
        f"per deg/s ((40): {c.reference_integrator_gain:.6g} = 2k)"
    )
    rows = max(len(lin.poles_z), len(c.reference_poles_z))
    print(
        f"{'poles z (reduced)':>26s}{'(40) zoh':>26s}{'s = log(z)/T [rad/s]':>26s}{'(40) [rad/s]':>26s}"
    )
    zs, zr = _roots(lin.poles_z), _roots(c.reference_poles_z)
    ss, sr = _roots(lin.poles_s), _roots(c.reference_poles_s)
    for i in range(rows):
        cells = [col[i] if i < len(col) else "" for col in (zs, zr, ss, sr)]
        print("".join(f"{x:>26s}" for x in cells))
    writers = {}
    if a.json:
        f = lin.full
        doc = {
            "command": "linearize",
            "preset": preset,
            "params_file": a.params,
            "rpm": a.rpm,
            "phase_deg": lin.phase_deg,
            "command_deg_s": lin.command_deg_s,
            "period_s": lin.period_s,
            "timestep_s": lin.timestep_s,
            "physics_steps": lin.physics_steps,
            "cam_enabled": False,
            "A": np.asarray(f.A),
            "B": np.asarray(f.B),
            "C": np.asarray(f.C),
            "D": np.asarray(f.D),
            "dt": lin.period_s,
            "states": list(lin.state_names),
            "state_units": list(lin.state_units),
            "fd_steps": lin.fd_steps,
            "fd_step_command": lin.fd_step_command,
            "reduced": {
                "A": np.asarray(lin.reduced.A),
                "B": np.asarray(lin.reduced.B),
                "C": np.asarray(lin.reduced.C),
                "D": np.asarray(lin.reduced.D),
                "dt": lin.period_s,
            },
            "hankel_singular_values": lin.hsv,
            "poles_z": lin.poles_z,
            "poles_s": lin.poles_s,
            "full_poles_z": np.linalg.eigvals(np.asarray(f.A)),
            "integrator_pole_z": zi,
            "integrator_gain": gain,
            "eq40": {
                "poles_z": c.reference_poles_z,
                "poles_s": c.reference_poles_s,
                "integrator_gain": c.reference_integrator_gain,
            },
            "comparison": {
                "omega_min": float(c.omega[0]),
                "omega_max": float(c.omega[-1]),
                "n_omega": int(c.omega.size),
                "max_db": c.max_db,
                "max_deg": c.max_deg,
                "at_db": c.at_db,
                "at_deg": c.at_deg,
                "reduced_max_db": c.reduced_max_db,
                "reduced_max_deg": c.reduced_max_deg,
                "bar_db": c.bar_db,
                "bar_deg": c.bar_deg,
                "passes": c.passes,
            },
            "units": {
                "A, B, C, D": "discrete time, x_{k+1} = A x_k + B u_k, y_k = C x_k + "
                "D u_k; u carrier speed command [deg/s], y cam phase [crank deg], x in "
                "state_units",
                "dt, period_s, timestep_s": "s",
                "rpm": "engine rpm",
                "phase_deg": "crank deg",
                "command_deg_s": "deg/s",
                "poles_z": "[real, imag], discrete",
                "poles_s": "[real, imag] rad/s, log(z)/T of the poles with |z| >= 1e-5",
                "integrator_gain": "crank deg/s per deg/s (lim (z-1) H(z)/T)",
                "hankel_singular_values": "crank deg per deg/s",
                "max_db": "dB",
                "max_deg": "deg",
                "at_db, at_deg, omega_*": "rad/s",
                "fd_steps": "per state, in state_units; fd_step_command deg/s",
            },
        }
        from ..fileio import write_json

        writers["--json"] = lambda tmp: write_json(tmp, doc)
    if a.plot:
        from ..render import figures

        curves = [
            figures.bode_curve("MuJoCo linearisation", c.omega, c.identified),
            figures.bode_curve("eq. (40), zoh", c.omega, c.reference, role="paper"),
        ]
        writers["--plot"] = lambda tmp: figures.bode_comparison(
            [{"curves": curves}],
            f"u -> phase at {a.rpm:g} rpm ({src}): MuJoCo model vs (40), "
            f"T = {lin.period_s * 1e3:g} ms",
            tmp,
            mag_label="magnitude [dB re 1 crank deg per deg/s]",
            phase_label="phase [deg]",
            size=(figures.SINGLE_COLUMN * 1.6, 4.6),
        )
    outs.write(writers)
    if not c.passes:
        print(
            f"evvt linearize: the linearisation differs from (40) by {c.max_db:.3g} dB, "
            f"{c.max_deg:.3g} deg (bar {c.bar_db:g} dB, {c.bar_deg:g} deg)",
            file=sys.stderr,
        )
        return 1
    return 0
