# evvt_mj.cli._common: what every command shares: parser classes, option types, parameters.
"""Shared pieces of the ``evvt`` commands: the argument parser that fails in one line
(exit status 2), the help formatters, the option types, the gear/oil/solver options and
the parameters they select (the output files: :mod:`evvt_mj.cli._outputs`)."""

from __future__ import annotations

import argparse
import math
import re

from ..params.groups import SolverParams

__all__ = [
    "PARAMS_HELP",
    "Parser",
    "Help",
    "TopHelp",
    "positive_float",
    "int_range",
    "positive_int",
    "gear_args",
    "PARAM_OPTIONS",
    "params_from_args",
    "one_line",
    "fmt_root",
    "as_option",
]

#: Help of every ``--params`` option.
PARAMS_HELP = (
    "parameter file (TOML, as written by `evvt params --dump`; any subset of its "
    "tables and fields): applied on top of --preset (default: the file's own "
    "`preset` key), explicit options override it; values are used as written "
    "(gear changes do not re-solve the paper preset's motor; oil acts on top of "
    "it either way)"
)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no traceback
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


class Help(argparse.ArgumentDefaultsHelpFormatter):
    """Shows ``(default: X)`` only where it says something: not for None, not for flags,
    not where the help text already names its default."""

    def _get_help_string(self, action):
        h = action.help or ""
        if (
            action.default in (None, False, argparse.SUPPRESS)
            or "default" in h.lower()
            or not action.option_strings
        ):
            return h
        return super()._get_help_string(action)


class TopHelp(argparse.HelpFormatter):
    """Each subcommand's name and purpose on one line of ``evvt --help``."""

    def __init__(self, prog):
        super().__init__(prog, max_help_position=18)
        self._action_max_length = 16  # the longest name, "design-occ", + indent


def positive_float(x):
    try:
        v = float(x)
    except ValueError:
        v = math.nan
    if not (v > 0 and v != float("inf")):
        raise argparse.ArgumentTypeError(f"{x!r}: must be a finite number > 0")
    return v


def int_range(lo: int, hi: int):
    def parse(x):
        try:
            v = int(x)
        except ValueError:
            v = None
        if v is None or not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{x!r}: must be an integer in {lo}..{hi}")
        return v

    parse.__name__ = f"integer {lo}..{hi}"
    return parse


def positive_int(x):
    try:
        v = int(x)
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"{x!r}: must be an integer >= 1")
    return v


def gear_args(p: argparse.ArgumentParser):
    g = p.add_argument_group("gears (Table 1 defaults)")
    g.add_argument("--sun-teeth", type=int, metavar="N", help="sun teeth ns [-] (default 30)")
    g.add_argument("--ring-teeth", type=int, metavar="N", help="ring teeth nr [-] (default 60)")
    g.add_argument("--planet-teeth", type=int, metavar="N", help="planet teeth np [-] (default 15)")
    g.add_argument("--planets", type=int, metavar="N", help="number of planets N [-] (default 3)")
    g.add_argument("--module", type=float, metavar="M", help="gear module [m] (default 1.5e-3)")
    o = p.add_argument_group("oil")
    o.add_argument("--oil", metavar="GRADE", help="oil grade (default 5W-20)")
    o.add_argument(
        "--oil-temp", type=float, metavar="DEG_C", help="oil temperature [deg C] (default 25)"
    )
    s = p.add_argument_group("solver")
    s.add_argument(
        "--dt",
        type=float,
        metavar="S",
        help=f"physics timestep [s] (default {SolverParams().timestep:g})",
    )
    p.add_argument("--no-teeth", action="store_true", help="omit the visual teeth")


#: Command-line option -> ``group__field`` of the parameters it overrides.
PARAM_OPTIONS = (
    ("sun_teeth", "gears__sun_teeth"),
    ("ring_teeth", "gears__ring_teeth"),
    ("planet_teeth", "gears__planet_teeth"),
    ("planets", "gears__n_planets"),
    ("module", "gears__module"),
    ("oil", "oil__grade"),
    ("oil_temp", "oil__temperature_c"),
    ("dt", "solver__timestep"),
)


def params_from_args(a, preset: str | None = None, **extra):
    """(parameters, preset name) for the options ``a``.

    The preset is ``--preset`` if given, else the ``--params`` file's ``preset`` key,
    else ``preset``, else paper.  Without a file the gear, oil and solver options of
    ``a`` and ``extra`` are ``group__field`` overrides of the preset function (the paper
    preset re-solves its motor for gear changes, and applies oil on top of the solve);
    with one, the file is read on top of the
    preset and they replace its values as they are."""
    from ..params.presets import PRESETS

    file = getattr(a, "params", None)
    name = getattr(a, "preset", None)
    if file:
        from ..params.paramfile import load_toml, toml_preset

        name = name or toml_preset(file)
    name = name or preset or "paper"
    kw = {}
    for opt, key in PARAM_OPTIONS:
        v = getattr(a, opt, None)
        if v is not None:
            kw[key] = v
    kw.update(extra)
    if file:
        p = load_toml(file, base=PRESETS[name]())
        return (p.replace(**kw) if kw else p), name
    return PRESETS[name](**kw), name


def one_line(e) -> str:
    return " ".join(str(e).split())


def fmt_root(re_im) -> str:
    """A pole or zero ``[real, imag]`` as text."""
    re_, im = re_im
    if abs(im) <= 1e-12 * max(1.0, abs(re_)):
        return f"{re_ + 0.0:.4g}"
    return f"{re_:.4g} {'+' if im >= 0 else '-'} {abs(im):.4g}j"


def as_option(error: ValueError, name: str, flag: str) -> ValueError:
    """A library error that names its argument (``name = value: rule``) reworded for the
    command line (``flag value: rule``)."""
    text = re.sub(rf"^{re.escape(name)} = ", f"{flag} ", str(error))
    return ValueError(text)
