# evvt_mj.validate.rows: one check result, and the helpers that make rows.
"""A check result (:class:`Row`): reference against model in one unit, and its error
(the kinds: see :mod:`evvt_mj.validate`)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..params.groups import EVVTParams

__all__ = ["Row", "KINDS", "SIG_TOL", "rows_markdown"]

#: The error kinds of a :class:`Row`.
KINDS = ("abs", "rel")


@dataclass
class Row:
    """One check result: ``reference`` vs ``model`` [``unit``] and its error.

    ``kind`` ``"abs"``: error = ``|model - reference|`` [``unit``]; ``"rel"``: error =
    ``|model - reference| / scale`` (``scale`` in ``unit``; dimensionless error).  The
    tolerance is in the error's unit.
    """

    check: str
    quantity: str
    reference: float
    model: float
    error: float
    tolerance: float
    unit: str
    kind: str = "abs"
    scale: float = 1.0  # what a "rel" error is divided by [unit]; 1.0 for "abs"
    point: str = ""  # the operating point (preset, gears, rpm) of an envelope row

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Row.kind: {self.kind!r} is not one of {KINDS}")

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)

    @property
    def verdict(self) -> str:
        return "pass" if self.passed else "FAIL"

    @property
    def error_unit(self) -> str:
        """The unit of ``error`` and ``tolerance``: the row's unit, or "" for "rel"."""
        return self.unit if self.kind == "abs" else ""

    def as_dict(self) -> dict:
        d = asdict(self)
        d["verdict"] = self.verdict
        return d


def _cell(text: str) -> str:
    """``text`` as one Markdown table cell: its pipes escaped, on one line."""
    return " ".join(str(text).split()).replace("|", "\\|")


def rows_markdown(rows, title: str = "") -> str:
    """The rows as one Markdown table (GitHub's pipe tables), one line per row, with an
    operating-point column when any row has a point, and a last line counting the passed
    and failed rows; ``title`` above it as a heading when given.  The numbers are those
    `evvt validate` prints (6 significant digits for the values, 3 for the error and its
    bar); an error's unit is the row's for ``abs``, none for ``rel``."""
    rows = list(rows)
    envelope = any(r.point for r in rows)
    head = ["check", "quantity", "reference", "model", "unit", "error", "bar", "kind", "verdict"]
    if envelope:
        head.insert(0, "operating point")
    lines = [f"## {title}", ""] if title else []
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [
            r.check,
            r.quantity,
            f"{r.reference:.6g}",
            f"{r.model:.6g}",
            r.unit,
            f"{r.error:.3g}",
            f"{r.tolerance:.3g}",
            r.kind,
            r.verdict,
        ]
        if envelope:
            cells.insert(0, r.point)
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    failed = sum(not r.passed for r in rows)
    lines += ["", f"{len(rows) - failed} passed, {failed} failed."]
    return "\n".join(lines) + "\n"


def _rel(check, quantity, reference, model, scale, tol, unit, point="") -> Row:
    """A "rel" row: error = |model - reference| / |scale|."""
    scale = abs(float(scale))
    err = abs(float(model) - float(reference)) / scale if scale else math.inf
    return Row(check, quantity, float(reference), float(model), err, tol, unit, "rel", scale, point)


def _abs(check, quantity, reference, model, tol, unit) -> Row:
    """An "abs" row: error = |model - reference| [unit]."""
    return Row(
        check,
        quantity,
        float(reference),
        float(model),
        abs(float(model) - float(reference)),
        tol,
        unit,
    )


#: Tolerance of the 4-significant-digit comparisons: after rounding, two numbers are either
#: equal (error 0, or float round-off below 1e-12) or differ by at least 1e-4 relative.
SIG_TOL = 1e-12


def _phasing(p: EVVTParams, deg_s: float) -> float:
    """A carrier speed offset [deg/s] that phases as fast as ``deg_s`` does on Table 1's
    gears (k = 3): the same phase rate, 2 k x offset crank deg/s (eq. (5)), for any gear
    set, so every check's run stays clear of the end stops."""
    return deg_s * 3.0 / p.gears.k


def _per_s(n: int) -> str:
    return "1/s" if n == 1 else f"1/s^{n}"


def _sig(x: float, n: int = 4) -> float:
    return float(f"{x:.{n - 1}e}")
