# evvt_mj.validate.rows: one check result, and the helpers that make rows.
"""A check result (:class:`Row`): reference against model in one unit, and its error
(the kinds: see :mod:`evvt_mj.validate`)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..params.groups import EVVTParams

__all__ = ["Row", "KINDS", "SIG_TOL"]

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
