# evvt_mj.cli.params: `evvt params --dump`, a preset's parameters as commented TOML.
"""``evvt params [--dump PATH]``: every parameter group as a ``[group]`` table
(:func:`evvt_mj.params.paramfile.dump_toml`), to stdout, or to PATH."""

from __future__ import annotations

import sys

from ._common import params_from_args
from ._outputs import Outputs

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    pa = add(
        "params",
        "a preset's parameters as commented TOML (for --params FILE)",
        description="Print every parameter group as a [group] table, each field with "
        "its description and unit (`evvt params` alone: the paper preset, on "
        "stdout), or write it to --dump PATH.  Edit it (or keep any subset "
        "of it) and pass it as --params FILE.",
    )
    pa.add_argument(
        "--dump",
        nargs="?",
        const="-",
        metavar="PATH",
        help="write the TOML to PATH (default, no PATH or '-': stdout)",
    )
    pa.add_argument(
        "--preset",
        choices=("paper", "bench"),
        help="the preset to write (default: the --params file's preset, else paper)",
    )
    pa.add_argument(
        "--params",
        metavar="FILE",
        help="start from this parameter file on top of --preset and write the full set it gives",
    )
    pa.set_defaults(func=run)


def run(a) -> int:
    from ..params.paramfile import dump_toml

    to_file = a.dump not in (None, "-")
    outs = Outputs()
    outs.add("--dump", a.dump if to_file else None)
    outs.check()
    p, name = params_from_args(a)
    text = dump_toml(p, name)
    if not to_file:
        sys.stdout.write(text)
        return 0
    from ..fileio import atomic_write

    outs.write({"--dump": lambda tmp: atomic_write(tmp, lambda f: f.write(text))})
    return 0
