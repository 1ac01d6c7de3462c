# evvt_mj.sim.orbit: the periodic steady state of a held actuator under the cam torque ripple.
"""Initial state of a held phase in the periodic steady state of the cam torque ripple.

While the phase is held (carrier command = ring speed) the cam torque of Fig. 5 still
varies over the engine cycle.  Its mean is carried by the governor's integral
(:func:`evvt_mj.physics.governor.hold_integral`); its ripple makes the carrier speed, the
governor states and the phase oscillate.  A run that starts with all of them at their
mean values starts *off* that periodic orbit, and a soft governor (the bench preset)
takes about a second to forget it: the phase wanders by several degrees first.  The
functions here put the state on the orbit instead.

The orbit of a linear system x' = A x + b T(t) with T of period P (one engine cycle,
720 crank deg) is x0 = (I - Phi)^-1 x_forced, Phi = exp(A P), x_forced the response
from rest over one period; the torque is held piecewise constant on ``n`` sub-steps
and each sub-step is integrated exactly.  The ripple of the phase itself is ignored
when the cam torque is evaluated (the cam angle is taken as crank angle + initial
phase; the ripple is a fraction of a degree).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from ..physics.analytic import mechanical_damping, total_inertia
from ..physics.camtorque import cam_torque
from .health import SimulationError
from .references import CYCLE_DEG, crank_rate_deg_s

__all__ = ["periodic_orbit", "cam_ripple", "governor_hold_state"]


def cam_ripple(p: EVVTParams, phase_deg: float, n: int = 720) -> np.ndarray:
    """Cam torque minus its mean [N m] on ``n`` equal sub-steps of one engine cycle from
    crank angle 0 (sampled at each sub-step's midpoint), with the phase held at
    ``phase_deg`` [crank deg]."""
    crank = (np.arange(n) + 0.5) * (CYCLE_DEG / n)
    t = cam_torque(crank + phase_deg, p.cam)
    return t - p.cam.friction_torque if p.cam.enabled else t


def periodic_orbit(A, b, ripple, period_s: float) -> np.ndarray:
    """State at the start of the period on the periodic orbit of x' = A x + b T(t).

    Parameters
    ----------
    A : (n, n) array
        State matrix; must have no eigenvalue whose exponential over the period is 1.
    b : (n,) array
        Input vector of the torque.
    ripple : (m,) array
        Torque held on ``m`` equal sub-steps of the period [N m].
    period_s : float
        Period [s].

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    import scipy.linalg

    A = np.atleast_2d(np.asarray(A, dtype=float))
    b = np.asarray(b, dtype=float).reshape(-1)
    n, m = A.shape[0], len(ripple)
    h = period_s / m
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A, b
    E = scipy.linalg.expm(M * h)
    Ad, bd = E[:n, :n], E[:n, n]
    # x <- Ad x + bd T_k over the sub-steps; the products bd T_k all at once (the same
    # roundings) and the matrix product into a buffer: a third less time per reset
    forced = bd * np.asarray(ripple, dtype=float)[:, None]
    x, ax = np.zeros(n), np.empty(n)
    dot, add = np.ascontiguousarray(Ad).dot, np.add
    for f in forced:
        dot(x, out=ax)
        add(ax, f, out=x)
    phi = np.linalg.matrix_power(Ad, m)
    return np.linalg.solve(np.eye(n) - phi, x)


def governor_hold_state(p: EVVTParams, phase_deg: float, rpm: float, n: int = 720) -> dict:
    """Deviations from the mean hold at the start of a run, on the ripple's orbit.

    Linearised carrier dynamics (eqs. (15)-(16) with Lm = 0, speed error e = -delta):
    J delta' = (K/R) Vdev - (K^2/R + B) delta - k Tripple,
    Vdev = kp e + ki I + (kd/tau)(e - F), I' = e, F' = (e - F)/tau (the governor (35)).

    Returns
    -------
    dict
        ``delta_rad_s`` carrier minus ring speed [rad/s], ``integral_rad`` governor
        integral minus its hold value [rad], ``filter_rad_s`` derivative-filter state
        [rad/s] (all 0 with the cam load or the governor off).
    """
    if not (math.isfinite(rpm) and rpm > 0):
        raise ValueError(f"rpm = {rpm!r}: must be a finite number > 0")
    zero = {"delta_rad_s": 0.0, "integral_rad": 0.0, "filter_rad_s": 0.0}
    if not (p.cam.enabled and p.governor.enabled):
        return zero
    m, g = p.motor, p.governor
    K, R = m.torque_constant, m.resistance
    J = total_inertia(p)
    Btot = K * K / R + mechanical_damping(p)
    kf = g.kd / g.derivative_tau
    # states delta, I, F; e = -delta
    A = np.array(
        [
            [(-(K / R) * (g.kp + kf) - Btot) / J, (K / R) * g.ki / J, -(K / R) * kf / J],
            [-1.0, 0.0, 0.0],
            [-1.0 / g.derivative_tau, 0.0, -1.0 / g.derivative_tau],
        ]
    )
    b = np.array([-p.gears.k / J, 0.0, 0.0])
    period = CYCLE_DEG / crank_rate_deg_s(rpm)
    if g.ki == 0:
        # no integral action: I does not act back, its mode is a pure integrator (no
        # periodic orbit of its own); the orbit of delta and F, with I held at its value
        keep = [0, 2]
        xs = periodic_orbit(A[np.ix_(keep, keep)], b[keep], cam_ripple(p, phase_deg, n), period)
        x = np.array([xs[0], 0.0, xs[1]])
    else:
        x = periodic_orbit(A, b, cam_ripple(p, phase_deg, n), period)
    if not np.all(np.isfinite(x)):
        raise SimulationError(
            "governor_hold_state: no periodic orbit of the governor (35) loop",
            0.0,
            detail="unstable governor?",
        )
    return {"delta_rad_s": float(x[0]), "integral_rad": float(x[1]), "filter_rad_s": float(x[2])}
