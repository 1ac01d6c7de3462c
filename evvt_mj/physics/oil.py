# evvt_mj.physics.oil: engine-oil viscosity (ASTM D341) and the Petroff damping law.
"""Oil viscosity from grade and temperature, and viscous damping of journal bearings.

Viscosity: ASTM D341 (Walther), log10 log10 Z = A - B log10 T, Z = nu + 0.7 +
exp(-1.47 - 1.84 nu - 0.51 nu^2), fitted through each grade's KV40 and KV100.
Density: rho(T) = rho15 (1 - 0.00065 (T - 15)).  Dynamic viscosity mu = rho nu.
Damping: Petroff's law for a lightly loaded journal bearing, T = 2 pi mu r^3 L w / c,
i.e. b = 2 pi mu r^3 L / c [N m s/rad].  Grade data: shared/notes/oil.md (Mobil /
Imperial Oil product data sheets).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "GRADES",
    "OilGrade",
    "kinematic_viscosity",
    "density",
    "dynamic_viscosity",
    "gear_set_damping",
    "petroff_damping",
    "walther_constants",
]


class OilGrade(tuple):
    """(kv40 [mm^2/s], kv100 [mm^2/s], rho15 [kg/m^3])."""

    __slots__ = ()

    def __new__(cls, kv40, kv100, rho15):
        return super().__new__(cls, (kv40, kv100, rho15))

    kv40 = property(lambda s: s[0])
    kv100 = property(lambda s: s[1])
    rho15 = property(lambda s: s[2])


#: Typical product data per grade (shared/notes/oil.md).
GRADES: dict[str, OilGrade] = {
    "0W-20": OilGrade(45.8, 8.7, 841.0),
    "5W-20": OilGrade(48.8, 8.3, 859.0),  # conventional
    "5W-20-synthetic": OilGrade(49.8, 8.9, 852.0),
    "5W-30": OilGrade(61.7, 11.0, 855.0),
    "10W-30": OilGrade(65.5, 10.5, 870.0),
    "10W-40": OilGrade(96.0, 14.4, 877.0),
    "15W-40": OilGrade(110.0, 14.65, 876.0),
    "SAE 30": OilGrade(101.0, 11.6, 890.0),
    "SAE 40": OilGrade(142.0, 14.3, 900.0),
}


def _grade(grade: str) -> OilGrade:
    try:
        return GRADES[grade]
    except KeyError:
        raise ValueError(f"grade = {grade!r}: unknown oil grade; one of {sorted(GRADES)}") from None


def _z(nu):
    return nu + 0.7 + np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu)


def walther_constants(grade: str) -> tuple[float, float]:
    """ASTM D341 constants (A, B) of a grade, from its KV40 and KV100 (T in kelvin)."""
    g = _grade(grade)
    t1, t2 = 313.15, 373.15
    y1 = math.log10(math.log10(_z(g.kv40)))
    y2 = math.log10(math.log10(_z(g.kv100)))
    b = (y1 - y2) / (math.log10(t2) - math.log10(t1))
    return y1 + b * math.log10(t1), b


def kinematic_viscosity(grade: str, temperature_c):
    """Kinematic viscosity [mm^2/s] of a grade at temperature_c [deg C] (ASTM D341).

    Solves Z(nu) = 10**10**(A - B log10 T) for nu by the fixed point
    nu = Z - 0.7 - exp(-1.47 - 1.84 nu - 0.51 nu^2): on nu >= 0 the map contracts by
    (1.84 + 1.02 nu) exp(...) <= 0.42 (below 3e-3 once nu > 2 cSt), so it converges to
    rounding in a few steps (at most 60 are allowed).  Z = 10**10**(...) > 1 > Z(0) = 0.93,
    so a root nu > 0 exists at every temperature; array input works.
    """
    a, b = walther_constants(grade)
    t = np.asarray(temperature_c, dtype=float) + 273.15
    if np.any(t <= 0):
        raise ValueError(f"temperature_c = {temperature_c!r}: must be above -273.15 deg C")
    z = 10.0 ** (10.0 ** (a - b * np.log10(t)))
    nu = np.maximum(z - 0.7, 0.0)
    for _ in range(60):
        nxt = z - 0.7 - np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu)
        done = np.all(np.abs(nxt - nu) <= 4 * np.finfo(float).eps * np.abs(nxt))
        nu = nxt
        if done:
            break
    else:
        raise ArithmeticError(f"kinematic_viscosity({grade!r}, {temperature_c!r}) did not converge")
    return float(nu) if nu.ndim == 0 else nu


def density(grade: str, temperature_c):
    """Density [kg/m^3]: rho15 (1 - 0.00065 (T - 15 C))."""
    g = _grade(grade)
    return g.rho15 * (1.0 - 0.00065 * (np.asarray(temperature_c, dtype=float) - 15.0))


def dynamic_viscosity(grade: str, temperature_c):
    """Dynamic viscosity mu [Pa s] = rho nu (1 mPa s = 1e-3 Pa s)."""
    mu = (
        density(grade, temperature_c) * np.asarray(kinematic_viscosity(grade, temperature_c)) * 1e-6
    )
    return float(mu) if np.ndim(mu) == 0 else mu


def petroff_damping(mu: float, radius: float, length: float, clearance: float) -> float:
    """Viscous damping of a journal bearing, b = 2 pi mu r^3 L / c [N m s/rad].

    Parameters
    ----------
    mu : float
        Dynamic viscosity [Pa s].
    radius, length, clearance : float
        Journal radius r, bearing length L and radial clearance c [m].
    """
    for name, v in (("mu", mu), ("radius", radius), ("length", length), ("clearance", clearance)):
        if not v > 0:
            raise ValueError(f"{name} = {v!r}: must be > 0")
    return 2.0 * math.pi * mu * radius**3 * length / clearance


def gear_set_damping(oil) -> dict[str, float]:
    """Petroff damping [N m s/rad] of each oil film of the gear set for an
    :class:`evvt_mj.params.OilParams`: ``pin`` (one planet pin, planet vs carrier),
    ``sun_ring`` (camshaft nose in the ring hub) and ``carrier_ring`` (carrier bearing).
    All zero when ``oil.enabled`` is False."""
    if not oil.enabled:
        return {"pin": 0.0, "sun_ring": 0.0, "carrier_ring": 0.0}
    mu = dynamic_viscosity(oil.grade, oil.temperature_c)
    s = oil.drag_scale
    return {
        "pin": s * petroff_damping(mu, oil.pin_radius, oil.pin_length, oil.pin_clearance),
        "sun_ring": s * petroff_damping(mu, oil.sun_radius, oil.sun_length, oil.sun_clearance),
        "carrier_ring": s
        * petroff_damping(mu, oil.carrier_radius, oil.carrier_length, oil.carrier_clearance),
    }
