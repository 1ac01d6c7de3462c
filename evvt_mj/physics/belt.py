# evvt_mj.physics.belt: the ring's mode on a compliant belt.
"""The ring's torsional mode on a compliant belt (beyond the paper).

The belt acts on th_r alone (:mod:`evvt_mj.physics.gearset` for the gear set's
coordinates and mass matrix); the crank side is a speed servo, which stands still on
the mode.  In (ring, carrier) the gear set is M q'' + C q' + K q = Q_motor with M the
rigid meshes' mass matrix, K the belt's spring on the ring, C the belt's damper on the
ring and the gear set's dampers (oil films, motor bearing), and Q_motor the motor's
torque on the carrier under the speed governor (35), whose integral and derivative
filter are two more states.  The governor's velocity gain is not light: the carrier's
own pole, (kdm + B) / J, lies within a factor of a few of the ring's mode once the
camshaft is on the sun, so the carrier is neither free nor held on the mode, and the
mode is found from the eigenvalues of the whole linear system, not by projecting the
dampers on an undamped shape.  The ring's mode is the pair of eigenvalues whose
eigenvectors move the ring more than the carrier (the governor's pair, the filter's
pole and the free rotation move the carrier), with the characteristic polynomial
s^2 + 2 zeta omega_n s + omega_n^2 = (s - lam1)(s - lam2): lam = -zeta omega_n +- j
omega_n sqrt(1 - zeta^2) while zeta < 1, two real poles beyond (heavy belt damping, or
the bench's oil films on a belt below about 100 N m/rad).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from .gearset import gear_set_damping_matrix, ring_carrier_mass_matrix

__all__ = ["belt_mode", "belt_max_timestep", "static_twist"]


def _state_matrix(p: EVVTParams) -> np.ndarray:
    """State matrix of the gear set on the belt about a held phase: states (th_r, th_c,
    w_r, w_c) and, with the governor on, its integral I and derivative filter F (35).

    The motor's torque on the carrier is (K/R)(V - K w_c) (eqs. (15)-(19), Lm = 0); the
    governor's voltage V = (kp + kd/tau) e + ki I - (kd/tau) F on the speed error
    e = -w_c (the command held), I' = e, F' = (e - F) / tau; without the governor the
    voltage is held and only the back-EMF damps the carrier."""
    M = ring_carrier_mass_matrix(p)
    Minv = np.linalg.inv(M)
    mo, g = p.motor, p.governor
    kr = mo.torque_constant / mo.resistance
    n = 6 if g.enabled else 4
    Q = np.zeros((2, n))  # generalised forces on (ring, carrier) per state
    Q[0, 0] = -p.belt.stiffness
    Q[:, 2:4] = -gear_set_damping_matrix(p)
    Q[0, 2] -= p.belt.damping
    Q[1, 3] -= kr * mo.torque_constant
    A = np.zeros((n, n))
    A[0, 2] = A[1, 3] = 1.0
    if g.enabled:
        tau = g.derivative_tau
        Q[1, 3] -= kr * (g.kp + g.kd / tau)
        Q[1, 4] = kr * g.ki
        Q[1, 5] = -kr * g.kd / tau
        A[4, 3] = -1.0
        A[5, 3], A[5, 5] = -1.0 / tau, -1.0 / tau
    A[2:4] = Minv @ Q
    return A


def belt_mode(p: EVVTParams) -> dict:
    """The ring's torsional mode on the belt, from the eigenvalues of the damped
    (ring, carrier) system (module docstring).

    Returns
    -------
    dict
        ``omega_rad_s`` natural frequency omega_n = sqrt(lam1 lam2) [rad/s] (|lam| of an
        oscillatory pair), ``frequency_hz``, ``zeta`` damping ratio
        -(lam1 + lam2) / (2 omega_n) [-] (above 1: overdamped, two real poles),
        ``inertia_kg_m2`` the inertia the belt's spring sees on the mode, k / omega_n^2
        [kg m^2], ``shape`` (ring, carrier) [-], the carrier's motion per unit ring
        motion in phase with it (the real part of the eigenvector's ratio; of the slower
        pole when overdamped); None for a rigid drive.
    """
    if p.belt.rigid:
        return None
    lam, vec = np.linalg.eig(_state_matrix(p))
    ring, carrier = np.abs(vec[0]), np.abs(vec[1])
    share = ring / np.maximum(ring + carrier, np.finfo(float).tiny)
    pair = np.argsort(share)[-2:]
    l1, l2 = lam[pair]
    if abs(l1.imag + l2.imag) > 1e-9 * max(abs(l1), abs(l2)):
        raise RuntimeError(
            f"belt_mode: the two ring-dominated eigenvalues {l1:.6g}, {l2:.6g} are not a "
            f"conjugate or a real pair (belt.stiffness = {p.belt.stiffness!r})"
        )
    w = math.sqrt(float((l1 * l2).real))
    i = max(pair, key=lambda j: (lam[j].imag, -abs(lam[j])))
    return {
        "omega_rad_s": w,
        "frequency_hz": w / (2 * math.pi),
        "zeta": float(-(l1 + l2).real / (2.0 * w)),
        "inertia_kg_m2": p.belt.stiffness / w**2,
        "shape": (1.0, float((vec[1, i] / vec[0, i]).real)),
    }


def belt_max_timestep(p: EVVTParams) -> float:
    """Largest physics step [s] for the belt's mode: omega_n dt <= 0.5 and, for its
    damping, 2 zeta omega_n dt <= 0.5 (overdamped: the sum of the two poles' rates,
    more than the faster one's).  The belt's spring and damper are explicit in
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
