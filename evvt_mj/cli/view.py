# evvt_mj.cli.view: `evvt view`, the closed loop live in MuJoCo's viewer.
"""``evvt view``: :func:`evvt_mj.render.viewer.view` with the run options of
:mod:`evvt_mj.cli._run`; without a display it says so and exits with status 1."""

from __future__ import annotations

import sys

from ..sim.health import SimulationError
from ._common import positive_float
from ._run import run_args, run_setup

#: This command renders with MuJoCo (the CLI keeps an OpenGL backend for it).
RENDERS = True

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    vw = add(
        "view",
        "the closed loop live in MuJoCo's viewer (needs a display)",
        description="Open mujoco.viewer.launch_passive on the parameterised model with "
        "the cam load on and the chosen controller running in real time "
        "(5 ms control periods, cam sensor events).  Without a display "
        "(DISPLAY / WAYLAND_DISPLAY unset) it says so and exits with status 1: "
        "render offline with `evvt animate` instead.",
    )
    run_args(
        vw,
        plant=False,
        duration_help="stop after this much simulated time [s] (default: run until the "
        "window is closed)",
    )
    vw.add_argument(
        "--slowmo",
        type=positive_float,
        default=1.0,
        metavar="SLOWMO",
        help="run SLOWMO times slower than real time [-]",
    )
    vw.add_argument("--no-teeth", action="store_true", help="omit the visual teeth")
    vw.set_defaults(func=run)


def run(a) -> int:
    from ..render import viewer

    if not viewer.display_available():
        print(viewer.NO_DISPLAY, file=sys.stderr)
        return 1
    s = run_setup(a, "view")
    print(
        f"evvt view: {a.controller}, {a.reference}, {s.rpm:g} rpm, {s.preset} preset; "
        "close the window to stop",
        flush=True,
    )
    try:
        return viewer.view(
            lambda: viewer.ControlLoop(
                s.controller, s.reference, s.params, s.rpm, teeth=not a.no_teeth
            ),
            slowmo=a.slowmo,
            duration_s=a.duration,
        )
    except (SimulationError, FloatingPointError) as e:
        print(f"evvt view: {e}", file=sys.stderr)
        return 1
