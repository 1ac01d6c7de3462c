# evvt_mj.physics.analytic: the analytic twin of the MuJoCo model, eqs. (14)-(20), (35), (40).
"""Transfer functions of the EVVT built from the same parameter object as the model.

Speeds are rad/s, torques N m, voltages V; the plant (40) maps a carrier speed command
to cam phase in crank degrees, with command and speed in one angle unit per second
(its gain 2 k = 6 is unit-free, so (40) applies as printed).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..params.groups import EVVTParams
from .gearset import sun_inertia
from .oil import gear_set_damping

if TYPE_CHECKING:  # python-control loads where a transfer function is built
    import control as ct

__all__ = [
    "reflected_inertia",
    "reflected_damping",
    "total_inertia",
    "mechanical_damping",
    "Ge",
    "Gm",
    "governor",
    "governor_loop",
    "disturbance_loop",
    "plant",
    "plant_ss",
    "phase_plant_ss",
]


def reflected_inertia(p: EVVTParams) -> float:
    """Jgears of eq. (14): the gears' inertia seen at the carrier with the ring held
    [kg m^2], from the bodies' mass properties, for any teeth and planet count.

    With the ring fixed, a carrier rotation of 1 turns the sun by k (eq. (7)), each
    planet by 1 - nr/np about its own axis (eq. (9)), and carries each planet's mass
    round the sun at a = rs + rp (eq. (12)):
    Jgears = k^2 Js + N [(1 - nr/np)^2 Jp + mp a^2], Js the sun's with the camshaft it
    is bolted to (:func:`evvt_mj.physics.gearset.sun_inertia`).  The carrier's own
    inertia and the motor rotor are Jc (eq. (15)), not part of Jgears.
    """
    g = p.gears
    js = sun_inertia(p)
    mp, jp, _ = g.planet_mass_props
    spin = 1.0 - g.ring_teeth / g.planet_teeth
    return g.k**2 * js + g.n_planets * (spin**2 * jp + mp * g.centre_distance**2)


def reflected_damping(p: EVVTParams) -> float:
    """Oil damping seen at the carrier with the ring held [N m s/rad].

    Each film damps a relative speed: planet vs carrier (ratio -nr/np per unit carrier
    speed), sun vs ring (ratio k), carrier vs ring (ratio 1)."""
    b = gear_set_damping(p.oil)
    g = p.gears
    return (
        g.n_planets * b["pin"] * (g.ring_teeth / g.planet_teeth) ** 2
        + b["sun_ring"] * g.k**2
        + b["carrier_ring"]
    )


def total_inertia(p: EVVTParams) -> float:
    """J = Jc + Jgears of eq. (16) [kg m^2] (Jc = rotor + carrier plate)."""
    return p.motor.rotor_inertia + p.gears.carrier_mass_props[1] + reflected_inertia(p)


def mechanical_damping(p: EVVTParams) -> float:
    """B of eq. (16) [N m s/rad]: motor bearings plus the reflected oil damping."""
    return p.motor.damping + reflected_damping(p)


def _den(p):
    import control as ct

    m = p.motor
    el = ct.tf([m.inductance, m.resistance], [1])
    return el * ct.tf([total_inertia(p), mechanical_damping(p)], [1]) + m.torque_constant**2, el


def Ge(p: EVVTParams, approximate: bool | None = None) -> ct.TransferFunction:
    """Voltage -> carrier speed, eq. (19) [rad/s per V].

    Ks / ((Lm s + Rm)(J s + B) + Ks Km); with ``approximate`` (default: when Lm = 0)
    the inductance is dropped as in (19)'s right-hand side."""
    import control as ct

    q = p if not approximate else p.replace(motor__inductance=0.0)
    den, _ = _den(q)
    return _normal(ct.tf([q.motor.torque_constant], [1]) / den)


def Gm(p: EVVTParams, approximate: bool | None = None) -> ct.TransferFunction:
    """Cam torque -> carrier speed, eq. (20) [rad/s per N m]:
    -(Lm s + Rm) k / ((Lm s + Rm)(J s + B) + Ks Km)."""
    q = p if not approximate else p.replace(motor__inductance=0.0)
    den, el = _den(q)
    return _normal(-q.gears.k * el / den)


def governor(p: EVVTParams) -> ct.TransferFunction:
    """Speed governor, eq. (35): Kmotor(s) = kp + ki/s + kd s/(tau s + 1) [V per rad/s]."""
    import control as ct

    g = p.governor
    return _normal(
        ct.tf([g.kp], [1]) + ct.tf([g.ki], [1, 0]) + ct.tf([g.kd, 0], [g.derivative_tau, 1])
    )


def governor_loop(p: EVVTParams) -> ct.TransferFunction:
    """Carrier speed command -> carrier speed with the governor closed, T(s) [-]
    (Sec. 3.2, from (33) and (35): (1350 s^2 + 22522.5 s + 2250) / (s^3 + 1455 s^2 + ...))."""
    import control as ct

    return _normal(ct.feedback(governor(p) * Ge(p), 1))


def disturbance_loop(p: EVVTParams) -> ct.TransferFunction:
    """Cam torque -> carrier speed with the governor closed [rad/s per N m]:
    Gm / (1 + Ge Kmotor), eqs. (18)-(20) with (35)."""
    import control as ct

    return _normal(Gm(p) * ct.feedback(ct.tf([1], [1]), governor(p) * Ge(p)))


def phase_plant_ss(p: EVVTParams) -> ct.StateSpace:
    """The closed-loop-ready plant of the analytic twin, continuous time.

    Inputs: carrier speed command minus ring speed [deg/s] (eq. (40)'s u) and cam torque
    minus its mean [N m] (the Gm path, eq. (20), through the governor loop).
    Outputs: cam phase change [crank deg] and carrier speed minus ring speed [deg/s].
    Phase = (2 k / s) (Wc - Wr), eq. (5); Wc - Wr = T(s) U + (180/pi) S(s) Tcam with T
    :func:`governor_loop` and S :func:`disturbance_loop`.
    """
    import control as ct

    su = ct.ss(governor_loop(p))
    sd = ct.ss(disturbance_loop(p) * (180.0 / np.pi))
    n1, n2 = su.nstates, sd.nstates
    n = n1 + n2 + 1
    A = np.zeros((n, n))
    B = np.zeros((n, 2))
    A[:n1, :n1], B[:n1, :1] = su.A, su.B
    A[n1 : n1 + n2, n1 : n1 + n2], B[n1 : n1 + n2, 1:] = sd.A, sd.B
    cw = np.hstack([su.C, sd.C, np.zeros((1, 1))])
    dw = np.hstack([su.D, sd.D])
    A[-1, :] = 2.0 * p.gears.k * cw  # phase' = 2 k (wc - wr)
    B[-1, :] = 2.0 * p.gears.k * dw
    C = np.vstack([np.eye(n)[-1:], cw])
    D = np.vstack([np.zeros((1, 2)), dw])
    return ct.ss(A, B, C, D)


def plant(p: EVVTParams) -> ct.TransferFunction:
    """Carrier speed command -> cam phase [crank deg per (deg/s)], eq. (40):
    Phi = (2 k / s) T(s) U (eq. (5) with the governor loop)."""
    import control as ct

    return _normal(2.0 * p.gears.k * governor_loop(p) * ct.tf([1], [1, 0]))


def plant_ss(p: EVVTParams) -> ct.StateSpace:
    """Eq. (40) in controllable (reachable) canonical form, as printed in the paper."""
    import control as ct

    sys, _ = ct.canonical_form(ct.ss(plant(p)), "reachable")
    return sys


def _normal(sys: ct.TransferFunction) -> ct.TransferFunction:
    """Cancel exact common factors and make the denominator monic."""
    import control as ct

    num = np.atleast_1d(np.squeeze(sys.num[0][0]))
    den = np.atleast_1d(np.squeeze(sys.den[0][0]))
    num = np.trim_zeros(num, "f") if np.any(num) else np.array([0.0])
    den = np.trim_zeros(den, "f")
    # remove common roots (pole-zero pairs produced by feedback algebra)
    zr, pr = list(np.roots(num)), list(np.roots(den))
    gain = num[0] / den[0]
    for z in list(zr):
        for i, pp in enumerate(pr):
            if abs(z - pp) <= 1e-9 * max(1.0, abs(pp)):
                zr.remove(z)
                pr.pop(i)
                break
    n = np.real_if_close(np.poly(zr)) * gain if zr else np.array([gain])
    d = np.real_if_close(np.poly(pr))
    return ct.tf(np.real(n), np.real(d))
