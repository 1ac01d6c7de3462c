# evvt_mj.physics.gearset: the gear set's mass and damping matrices.
"""The gear set linearised: its mass and damping matrices, from the kinematics.

With a compliant belt (:class:`evvt_mj.params.BeltParams`) the crank drive, a speed
source at half crank speed, reaches the ring through a spring k and damper c.  The gear
set has two degrees of freedom, the ring and carrier angles (th_r, th_c); the others
follow from the meshes:

* sun (Willis, eq. (1)): th_s = k th_c + (1 - k) th_r, k = 1 + nr/ns;
* each planet about its pin, relative to the carrier (eq. (9)):
  th_p = rho (th_r - th_c), rho = nr/np; its absolute spin th_c + th_p;
* each planet's centre circles the sun with the carrier, at a = rs + rp (eq. (12)).

The kinetic energy gives the 2 x 2 mass matrix in (th_r, th_c)
(:func:`ring_carrier_mass_matrix`), the joint-space one
(:func:`gear_set_mass_matrix`) projected on those two motions; the dampers likewise
(:func:`gear_set_damping_matrix`); :func:`gear_set_matrices` assembles the linear model
about a held phase that the belt's mode (:mod:`evvt_mj.physics.belt`) and the ripple's
load (:mod:`evvt_mj.physics.ripple`) use.
"""

from __future__ import annotations

import numpy as np

from ..params.groups import EVVTParams
from .oil import gear_set_damping

__all__ = [
    "sun_inertia",
    "ring_carrier_mass_matrix",
    "gear_set_mass_matrix",
    "gear_set_damping_matrix",
    "gear_set_matrices",
]


def sun_inertia(p: EVVTParams) -> float:
    """Axial inertia of the sun's body [kg m^2]: the sun gear (a solid disc,
    ``gears.sun_mass_props``) and the camshaft it is bolted to (``cam.camshaft_inertia``),
    which turn as one."""
    return p.gears.sun_mass_props[1] + p.cam.camshaft_inertia


def ring_carrier_mass_matrix(p: EVVTParams, ring_drive: bool = False) -> np.ndarray:
    """Mass matrix of the gear set in (ring angle, carrier angle) [kg m^2]:
    :func:`gear_set_mass_matrix` on the two motions the rigid meshes allow (module
    docstring: sun k th_c + (1 - k) th_r, each planet rho (th_r - th_c)), V^T M V.
    Written out,

    M_rr = Jr + (1 - k)^2 Js + N rho^2 Jp,
    M_rc = k (1 - k) Js + N rho (1 - rho) Jp,
    M_cc = Jrotor + Jc + k^2 Js + N [(1 - rho)^2 Jp + mp a^2]  (= J of eq. (16)),

    Jr, Jc, Jp the bodies' polar inertias, Js the sun's with the camshaft, mp a planet's mass.  ``ring_drive``: add the
    drive's inertia ``engine.ring_armature`` to the ring (the rigid drive's model)."""
    g = p.gears
    k, rho = g.k, g.ring_teeth / g.planet_teeth
    V = np.zeros((3 + g.n_planets, 2))  # (ring, carrier, sun, planets) per (th_r, th_c)
    V[0, 0], V[1, 1], V[2] = 1.0, 1.0, (1.0 - k, k)
    V[3:] = (rho, -rho)
    return V.T @ gear_set_mass_matrix(p, ring_drive) @ V


def gear_set_mass_matrix(p: EVVTParams, ring_drive: bool | None = None) -> np.ndarray:
    """Mass matrix [kg m^2] of the gear set in its joint coordinates (ring, carrier, sun,
    planet_0 ..), each planet's hinge relative to the carrier (its absolute spin
    th_c + th_p), its centre on the carrier at a = rs + rp.  ``ring_drive``: the ring with
    the drive's inertia ``engine.ring_armature``; default as the model has it, with it
    when the drive is rigid, alone behind a belt."""
    g = p.gears
    _, jr, _ = g.ring_mass_props
    _, jc, _ = g.carrier_mass_props
    js = sun_inertia(p)
    mp, jp, _ = g.planet_mass_props
    n = 3 + g.n_planets
    M = np.zeros((n, n))
    drive = p.belt.rigid if ring_drive is None else ring_drive
    M[0, 0] = jr + (p.engine.ring_armature if drive else 0.0)
    M[1, 1] = p.motor.rotor_inertia + jc + g.n_planets * (jp + mp * g.centre_distance**2)
    M[2, 2] = js
    for i in range(g.n_planets):
        M[3 + i, 3 + i] = jp
        M[1, 3 + i] = M[3 + i, 1] = jp
    return M


def gear_set_damping_matrix(p: EVVTParams) -> np.ndarray:
    """The gear set's dampers in (ring angle, carrier angle) [N m s/rad]: each damps its
    own relative speed (sun-ring film: sun - ring = k (th_c - th_r); carrier-ring film:
    th_c - th_r; pin films: th_p = rho (th_r - th_c); the motor bearing on th_c)."""
    g = p.gears
    b = gear_set_damping(p.oil)
    rho = g.ring_teeth / g.planet_teeth
    D = np.zeros((2, 2))
    for c, v in (
        (b["sun_ring"], (-g.k, g.k)),
        (b["carrier_ring"], (-1.0, 1.0)),
        (g.n_planets * b["pin"], (rho, -rho)),
        (p.motor.damping, (0.0, 1.0)),
    ):
        D += c * np.outer(v, v)
    return D


def gear_set_matrices(p: EVVTParams) -> dict:
    """The gear set linearised about a held phase, without the motor's drive:
    M q'' + D q' + S q = generalised forces.

    Degrees of freedom (crank drive, ring, carrier) behind a belt, (ring, carrier) for
    the rigid drive; the sun th_s = k th_c + (1 - k) th_r (Willis, eq. (1)).  M from
    :func:`ring_carrier_mass_matrix` (the rigid ring with the drive's inertia
    ``engine.ring_armature``, behind a belt the crank with it), the drive's velocity
    servo ``engine.ring_servo_gain`` a damper to ground, the belt's spring and damper
    between the ring and the crank, :func:`gear_set_damping_matrix` on (ring, carrier);
    the meshes rigid and without play (``gears.mesh_kind`` "rigid"; elastic meshes and
    backlash are not in it).

    Returns
    -------
    dict
        ``M`` [kg m^2], ``D`` [N m s/rad], ``S`` [N m/rad] (n x n), ``sun`` dth_s/dq [-],
        ``drive``, ``ring``, ``carrier`` the indices of those angles.
    """
    g, eng, be = p.gears, p.engine, p.belt
    M2 = ring_carrier_mass_matrix(p, ring_drive=be.rigid)
    D2 = gear_set_damping_matrix(p)
    if be.rigid:
        M, D, S = M2, D2.copy(), np.zeros((2, 2))
        D[0, 0] += eng.ring_servo_gain
        return {
            "M": M,
            "D": D,
            "S": S,
            "sun": np.array([1.0 - g.k, g.k]),
            "drive": 0,
            "ring": 0,
            "carrier": 1,
        }
    M, D, S = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    M[0, 0], M[1:, 1:] = eng.ring_armature, M2
    D[1:, 1:] = D2
    D[0, 0] += eng.ring_servo_gain
    v = np.array([-1.0, 1.0, 0.0])  # belt = ring - crank
    D += be.damping * np.outer(v, v)
    S += be.stiffness * np.outer(v, v)
    return {
        "M": M,
        "D": D,
        "S": S,
        "sun": np.array([0.0, 1.0 - g.k, g.k]),
        "drive": 0,
        "ring": 1,
        "carrier": 2,
    }
