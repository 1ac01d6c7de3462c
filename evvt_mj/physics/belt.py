# evvt_mj.physics.belt: the ring's mode on a compliant belt.
"""The ring's torsional mode on a compliant belt (beyond the paper).

The belt acts on th_r alone (:mod:`evvt_mj.physics.gearset` for the gear set's
coordinates and mass matrix), so with the carrier free (its own inertia, the motor
rotor's, is 400 times the ring side's) the mode is a single inertia on the spring:
omega_n^2 = k / J, J = M_rr - M_rc^2 / M_cc (the two-inertia formula with the crank side
infinitely stiff: the drive is a speed servo), mode shape (1, -M_rc / M_cc).  Its damping
ratio is zeta = c_mode / (2 J omega_n), c_mode the dampers (belt, oil films, motor
bearing, the motor's velocity gain) projected on the mode shape, valid for light damping
(the slow mode - the carrier's - is far below).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from .gearset import gear_set_damping_matrix, ring_carrier_mass_matrix

__all__ = ["belt_mode", "belt_max_timestep", "static_twist"]


def _motor_gain(p: EVVTParams) -> float:
    """The motor's velocity feedback on th_c [N m s/rad]: the back-EMF K^2/R with the
    governor off, the governor's velocity gain kdm with it on."""
    from .governor import motor_controller

    mo = p.motor
    return (
        motor_controller(p).explicit_gain
        if p.governor.enabled
        else mo.torque_constant**2 / mo.resistance
    )


def _mode_damping(p: EVVTParams, shape) -> float:
    """Dampers projected on a (ring, carrier) motion [N m s/rad]: the belt's on the ring
    (against the crank drive, which stands still on the mode), the gear set's
    (:func:`~evvt_mj.physics.gearset.gear_set_damping_matrix`) and the motor's velocity feedback on th_c."""
    r, c = shape
    v = np.array([r, c])
    return (
        p.belt.damping * r * r + float(v @ gear_set_damping_matrix(p) @ v) + _motor_gain(p) * c * c
    )


def belt_mode(p: EVVTParams) -> dict:
    """The ring's torsional mode on the belt.

    Returns
    -------
    dict
        ``omega_rad_s`` undamped natural frequency omega_n [rad/s], ``frequency_hz``,
        ``zeta`` damping ratio [-], ``inertia_kg_m2`` the modal inertia J [kg m^2],
        ``shape`` (ring, carrier) [-]; None for a rigid drive.
    """
    if p.belt.rigid:
        return None
    M = ring_carrier_mass_matrix(p)
    shape = (1.0, float(-M[0, 1] / M[1, 1]))
    J = float(M[0, 0] - M[0, 1] ** 2 / M[1, 1])
    w = math.sqrt(p.belt.stiffness / J)
    return {
        "omega_rad_s": w,
        "frequency_hz": w / (2 * math.pi),
        "zeta": float(_mode_damping(p, shape) / (2 * J * w)),
        "inertia_kg_m2": J,
        "shape": shape,
    }


def belt_max_timestep(p: EVVTParams) -> float:
    """Largest physics step [s] for the belt's mode: omega_n dt <= 0.5 and, for its
    damping, 2 zeta omega_n dt <= 0.5.  The belt's spring and damper are explicit in
    MuJoCo's leapfrog (the damper on the extrapolated speed, evvt_mj.physics.governor), stable
    for omega dt < 2; at 0.5 the mode's frequency is 1 % high, (omega dt)^2 / 24.
    Infinite for a rigid drive."""
    m = belt_mode(p)
    if m is None:
        return math.inf
    return 0.5 / max(m["omega_rad_s"], 2.0 * m["zeta"] * m["omega_rad_s"])


def static_twist(p: EVVTParams, sun_torque_nm: float) -> float:
    """The belt's static twist [cam rad, ring ahead of the crank drive] under a steady
    torque ``sun_torque_nm`` [N m] loading the sun: the ring carries (nr/ns) T (eqs.
    (8)-(11) at rest), which the belt holds as k x.  0 for a rigid drive."""
    if p.belt.rigid:
        return 0.0
    return p.gears.ring_teeth / p.gears.sun_teeth * sun_torque_nm / p.belt.stiffness
