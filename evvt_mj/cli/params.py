# evvt_mj.cli.params: `evvt params --dump`, a preset's parameters as commented TOML.
"""``evvt params --dump [PATH]``: every parameter group as a ``[group]`` table
(:func:`evvt_mj.paramfile.dump_toml`), to PATH or stdout."""
from __future__ import annotations

import sys

from ._common import params_from_args

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    pa = add("params", "a preset's parameters as commented TOML (for --params FILE)",
             description="Write every parameter group as a [group] table, each field with "
                         "its description and unit, to PATH or stdout.  Edit it (or keep any "
                         "subset of it) and pass it as --params FILE.")
    pa.add_argument("--dump", nargs="?", const="-", required=True, metavar="PATH",
                    help="write the TOML to PATH (no PATH or '-': stdout)")
    pa.add_argument("--preset", choices=("paper", "bench"),
                    help="the preset to write (default: the --params file's preset, else paper)")
    pa.add_argument("--params", metavar="FILE",
                    help="start from this parameter file on top of --preset and write the full "
                         "set it gives")
    pa.set_defaults(func=run)


def run(a) -> int:
    from ..paramfile import dump_toml
    p, name = params_from_args(a)
    text = dump_toml(p, name)
    if a.dump in (None, "-"):
        sys.stdout.write(text)
        return 0
    from ..fileio import atomic_write
    print(f"wrote {atomic_write(a.dump, lambda f: f.write(text))}")
    return 0
