# evvt_mj.params.fields: the rules the parameter groups check their fields against.
"""Field checks of the parameter dataclasses (:mod:`evvt_mj.params`).

Every failure is a :class:`ValueError` that names the field, the value and the rule:
``"gears.module = -1.0: must be a finite number in [5e-05, 0.1] m (...)"``.

A field's type is its annotation (``float``, ``int``, ``bool``, ``str``) and its bounds,
if any, are :class:`Bounds` in the field's metadata (declared with :func:`bounded`);
:func:`check_fields` checks both and normalises the value to the Python type (a numpy
integer or float becomes ``int`` or ``float``; an ``int`` given for a ``float`` field
becomes ``float``), so every parameter set holds plain Python values.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields

__all__ = [
    "fail",
    "typed",
    "Bounds",
    "bounded",
    "positive",
    "nonneg",
    "field_bounds",
    "check_fields",
    "check_number",
]


def fail(section: str, name: str, value, rule: str):
    raise ValueError(f"{section}.{name} = {value!r}: {rule}")


def check_number(name: str, value, positive: bool = False) -> float:
    """``float(value)`` if ``value`` is a finite real number (a Python or numpy int or
    float, not a bool) and, with ``positive``, > 0; else ValueError ``"name = value: must
    be a finite number[ > 0]"``.  The one number check of the arguments that are not
    parameter fields (run options, references, identification settings)."""
    if (
        isinstance(value, bool)
        or _is_numpy_bool(value)
        or not isinstance(value, numbers.Real)
        or not math.isfinite(value)
    ):
        raise ValueError(
            f"{name} = {value!r}: must be a finite number" + (" > 0" if positive else "")
        )
    if positive and not value > 0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return float(value)


def _is_numpy_bool(v) -> bool:
    return type(v).__module__ == "numpy" and type(v).__name__ in ("bool_", "bool")


def typed(group: str, f, v):
    """``v`` checked against the annotation of field ``f`` and returned as the plain
    Python type: a float field takes any real number but a bool (numpy's included) and
    returns a ``float``; an int field any integer but a bool (``int``); a bool field
    only ``True``/``False`` (or numpy's); a str field a ``str``."""
    t = f.type if isinstance(f.type, str) else getattr(f.type, "__name__", "")
    is_bool = isinstance(v, bool) or _is_numpy_bool(v)
    if t == "float":
        if is_bool or not isinstance(v, numbers.Real):
            fail(group, f.name, v, "must be a number")
        return float(v)
    if t == "int":
        if is_bool or not isinstance(v, numbers.Integral):
            fail(group, f.name, v, "must be an integer")
        return int(v)
    if t == "bool":
        if not is_bool:
            fail(group, f.name, v, "must be true or false (a bool)")
        return bool(v)
    if t == "str" and not isinstance(v, str):
        fail(group, f.name, v, "must be a string")
    return v


def _num(x: float) -> str:
    return f"{x:.6g}"


@dataclass(frozen=True)
class Bounds:
    """Allowed values of a numeric field: ``lo`` .. ``hi`` (None: unbounded on that side;
    ``lo_open``/``hi_open``: the bound itself excluded), in ``unit``; ``why`` is the
    reason quoted in the error message."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    why: str = ""

    def holds(self, v) -> bool:
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        return self.hi is None or (v < self.hi if self.hi_open else v <= self.hi)

    def text(self) -> str:
        """The bounds in words: ``> 0``, ``>= 0``, ``in [5e-05, 0.1] m``."""
        u = f" {self.unit}" if self.unit else ""
        if self.lo is not None and self.hi is not None:
            a, b = "(" if self.lo_open else "[", ")" if self.hi_open else "]"
            return f"in {a}{_num(self.lo)}, {_num(self.hi)}{b}{u}"
        if self.lo is not None:
            return f"{'>' if self.lo_open else '>='} {_num(self.lo)}{u}"
        if self.hi is not None:
            return f"{'<' if self.hi_open else '<='} {_num(self.hi)}{u}"
        return "any value"

    def rule(self, kind: str) -> str:
        what = "an integer" if kind == "int" else "a finite number"
        why = f" ({self.why})" if self.why else ""
        return f"must be {what}{'' if self.text() == 'any value' else ' ' + self.text()}{why}"


def bounded(default, lo=None, hi=None, *, lo_open=False, hi_open=False, unit="", why=""):
    """A dataclass field with ``default`` and :class:`Bounds` ``lo`` .. ``hi``."""
    return field(default=default, metadata={"bounds": Bounds(lo, hi, lo_open, hi_open, unit, why)})


def positive(default, unit=""):
    """A field that must be > 0 (a finite number)."""
    return bounded(default, 0.0, lo_open=True, unit=unit)


def nonneg(default, unit=""):
    """A field that must be >= 0 (a finite number)."""
    return bounded(default, 0.0, unit=unit)


def field_bounds(f) -> Bounds | None:
    """The :class:`Bounds` of dataclass field ``f`` (None: a type check only)."""
    return f.metadata.get("bounds")


def check_fields(section: str, obj) -> None:
    """Type-check, normalise and bound-check every field of the frozen dataclass ``obj``
    (called first in each group's ``__post_init__``; cross-field rules follow it)."""
    for f in fields(obj):
        v = typed(section, f, getattr(obj, f.name))
        object.__setattr__(obj, f.name, v)
        kind = f.type if isinstance(f.type, str) else f.type.__name__
        if kind == "float" and not math.isfinite(v):
            b = field_bounds(f) or Bounds()
            fail(section, f.name, v, b.rule(kind))
        b = field_bounds(f)
        if b is not None and not b.holds(v):
            fail(section, f.name, v, b.rule(kind))
