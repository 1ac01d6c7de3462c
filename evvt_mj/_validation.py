# evvt_mj._validation: the rules the parameter groups check their fields against.
"""Field checks of the parameter dataclasses (:mod:`evvt_mj.params`).

Every failure is a :class:`ValueError` that names the field, the value and the rule:
``"gears.module = -1.0: must be a finite number > 0"``.
"""
from __future__ import annotations

import math

__all__ = ["fail", "positive", "nonneg", "integer", "typed"]


def fail(section: str, name: str, value, rule: str):
    raise ValueError(f"{section}.{name} = {value!r}: {rule}")


def positive(section, obj, *names):
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            fail(section, n, v, "must be a finite number > 0")


def nonneg(section, obj, *names):
    for n in names:
        v = getattr(obj, n)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            fail(section, n, v, "must be a finite number >= 0")


def integer(section, obj, name, minimum):
    v = getattr(obj, name)
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        fail(section, name, v, f"must be an integer >= {minimum}")


def typed(group: str, f, v):
    """``v`` checked against the annotation of field ``f`` (int -> float for floats)."""
    t = f.type if isinstance(f.type, str) else getattr(f.type, "__name__", "")
    if t == "float":
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            fail(group, f.name, v, "must be a number")
        return float(v)
    if t == "int" and (isinstance(v, bool) or not isinstance(v, int)):
        fail(group, f.name, v, "must be an integer")
    if t == "bool" and not isinstance(v, bool):
        fail(group, f.name, v, "must be true or false")
    if t == "str" and not isinstance(v, str):
        fail(group, f.name, v, "must be a string")
    return v
