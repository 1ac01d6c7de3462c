# controllers.sampletable: the built-in presets' sampled laws, computed by python-control.
"""The table :mod:`controllers._sampled`: the laws of the built-in presets as
python-control samples and realises them, written as Python source.

A run with a built-in controller then steps the table's coefficients without importing
python-control (whose SciPy and matplotlib imports dominate the start-up of every process
of a sweep; scripts/benchmark_speed.py times the start-up).  The table holds the laws of
every preset of :data:`controllers.registry.REGISTRY` at its defaults and, for a preset
with a feedforward filter, with ``ff_tau_s = 0`` (the backward difference: the command
line's ``--ff-tau`` default).  Each entry is computed here by
:class:`controllers.DiscreteTF` of :func:`controllers.linear.build_law`, the path of any
other law, so its coefficients are python-control's bit for bit (a float's ``repr`` is
exact); a test recomputes the table and compares it with the file.

``python -m controllers.sampletable`` rewrites ``controllers/_sampled.py`` (after a
preset's parameters change, or python-control, SciPy or NumPy give other bits).
"""

from __future__ import annotations

import inspect
import sys
from importlib.metadata import version
from pathlib import Path

import numpy as np

from . import registry
from .linear import DiscreteTF, build_law, law_key

__all__ = ["preset_laws", "table", "source", "write", "TABLE_PATH"]

#: The file :func:`write` writes (the module :mod:`controllers._sampled`).
TABLE_PATH = Path(__file__).with_name("_sampled.py")


def _discrete_tfs(controller):
    """The :class:`DiscreteTF` parts of a controller, in order (through sums, a PD's and
    a reference slope's ``discrete_tf``)."""
    if isinstance(controller, DiscreteTF):
        yield controller
    for part in getattr(controller, "parts", ()):
        yield from _discrete_tfs(part)
    inner = getattr(controller, "discrete_tf", None)
    if inner is not None:
        yield from _discrete_tfs(inner)


def preset_laws() -> list[tuple]:
    """(law, method, period_s [s]) of every law the built-in presets sample, at their
    defaults and with ``ff_tau_s = 0`` where a preset takes it; sorted by key, no repeats."""
    out = {}
    for name, entry in registry.REGISTRY.items():
        variants = [{}]
        if "ff_tau_s" in inspect.signature(entry.factory).parameters:
            variants.append({"ff_tau_s": 0.0})
        for kw in variants:
            for d in _discrete_tfs(registry.make(name, **kw)):
                out[law_key(d.law, d.method, d.period_s)] = (d.law, d.method, d.period_s)
    return [out[k] for k in sorted(out)]


def _floats(a) -> list:
    return np.asarray(a, dtype=float).tolist()


def table() -> dict:
    """key (:func:`controllers.linear.law_key`) -> the entry of each preset law, computed
    by python-control: ``method``, the realisation ``A``, ``B``, ``C``, ``D`` of
    ``ct.ss`` of the sampled system and that system's ``num``, ``den`` (descending powers
    of z), as nested lists of floats."""
    out = {}
    for law, method, period_s in preset_laws():
        d = DiscreteTF(build_law(law), period_s=period_s, method=method)
        ss, tf = d.state_space, d.discrete
        out[law_key(law, method, period_s)] = {
            "method": method,
            "A": _floats(ss.A),
            "B": _floats(ss.B),
            "C": _floats(ss.C),
            "D": _floats(ss.D),
            "num": _floats(tf.num[0][0]),
            "den": _floats(tf.den[0][0]),
        }
    return out


def source() -> str:
    """The text of ``controllers/_sampled.py`` for :func:`table`."""
    made_with = {name: version(name) for name in ("control", "scipy", "numpy")}
    return (
        "# controllers._sampled: the built-in presets' laws as python-control samples them.\n"
        '"""The laws of the built-in presets, sampled and realised by python-control: written by\n'
        "``python -m controllers.sampletable`` (:mod:`controllers.sampletable`), not by hand.\n\n"
        "``TABLE`` maps :func:`controllers.linear.law_key` of (law, method, period_s) to the\n"
        "discretisation method, the realisation ``A``, ``B``, ``C``, ``D`` that is stepped\n"
        "(``ct.ss`` of ``ct.sample_system``) and the sampled transfer function's ``num``,\n"
        "``den`` (descending powers of z); input crank deg, output deg/s.\n"
        '"""\n\n'
        "#: the versions the table was computed with\n"
        f"MADE_WITH = {made_with!r}\n\n"
        f"TABLE = {_format(table())}\n"
    )


def _format(tab: dict) -> str:
    """``tab`` as Python source: an entry a block, a matrix row a line."""
    lines = ["{"]
    for key, entry in tab.items():
        lines.append(f"    {key!r}: {{")
        for field, value in entry.items():
            if isinstance(value, list) and value and isinstance(value[0], list):
                rows = ",\n".join(f"            {row!r}" for row in value)
                lines.append(f"        {field!r}: [\n{rows},\n        ],")
            else:
                lines.append(f"        {field!r}: {value!r},")
        lines.append("    },")
    lines.append("}")
    return "\n".join(lines)


def write(path: Path = TABLE_PATH) -> Path:
    """Write :func:`source` to ``path`` (default: the package's ``_sampled.py``), to a
    temporary file beside it first and then renamed, so a failure leaves the old table."""
    import os
    import tempfile

    path = Path(path)
    text = source()
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.part.", suffix=".py", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def main(argv=None) -> int:
    """``python -m controllers.sampletable [PATH]``: recompute the table with python-control
    and write it (default: the package's ``_sampled.py``)."""
    import argparse

    ap = argparse.ArgumentParser(
        prog="python -m controllers.sampletable",
        description="Recompute the built-in presets' sampled laws "
        "with python-control and write the table.",
    )
    ap.add_argument(
        "path",
        nargs="?",
        default=str(TABLE_PATH),
        help=f"where to write it (default: {TABLE_PATH})",
    )
    a = ap.parse_args(argv)
    print(f"wrote {write(a.path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
