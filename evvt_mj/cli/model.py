# evvt_mj.cli.model: `evvt model`, write the parameterised MJCF.
"""``evvt model --export PATH``: the MJCF of a preset (and options), loadable on its own."""

from __future__ import annotations

from ._common import PARAMS_HELP, gear_args, params_from_args
from ._outputs import Outputs

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    m = add("model", "write the parameterised MJCF (loadable on its own)")
    gear_args(m)
    m.add_argument(
        "--preset",
        choices=("paper", "bench"),
        help="parameter set: paper (Sec. 3.2, (33)-(35)) or bench (Sec. 5-7); the "
        "gear, oil and solver options override it (default: the --params "
        "file's preset, else paper)",
    )
    m.add_argument("--params", metavar="FILE", help=PARAMS_HELP)
    m.add_argument(
        "--export",
        required=True,
        metavar="PATH",
        help=(
            "output .xml path (MJCF; it cannot carry the compiled model's stiffened mesh "
            "rows, evvt_mj.mjmodel.build.MESH_INVWEIGHT_SCALE, so a run of it slips a "
            "little more at the meshes than `evvt simulate`'s)"
        ),
    )
    m.set_defaults(func=run)


def run(a) -> int:
    from ..mjmodel.build import export_model

    outs = Outputs()
    outs.add("--export", a.export)
    outs.check()
    p, _ = params_from_args(a)
    outs.write({"--export": lambda tmp: export_model(tmp, p, teeth=not a.no_teeth)})
    return 0
