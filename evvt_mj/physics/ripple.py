# evvt_mj.physics.ripple: the cam ripple's mean load.
"""The cam ripple's mean load (:func:`ripple_load`, beyond the paper).

The cam torque T(theta) of Fig. 5 depends
on the camshaft angle; over whole turns its work is its angle mean, the friction T_f.  When
the sun's speed ripples, w = w0 + w~, the time mean of the torque differs from T_f:
<T w> = T_f w0 exactly, so <T> = T_f - <T~ w~> / w0.  To first order w~ = -Y T~, Y(j w)
the sun's driving-point mobility (:func:`sun_mobility`, the gear set linearised about the
hold), hence

    <T> - T_f = (1 / w0) sum_m |T_m|^2 / 2 Re Y(j m W),

T_m the amplitude of the m-th harmonic per camshaft turn (W = w0): the power the dampers
take out of the ripple, paid by the drives as a mean load.  Behind a soft belt the ring
(and the sun with it) moves against the belt on the ripple while the carrier, on the
motor's inertia, stands still, so the oil films see the ripple and Re Y is large; the
carrier carries k times the extra load at the hold (eqs. (8)-(11)), i.e. (R/K) k <T>
more voltage (:func:`ripple_hold`).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from .gearset import gear_set_matrices

__all__ = ["motor_impedance", "sun_mobility", "cam_harmonics", "ripple_load", "ripple_hold"]


def motor_impedance(p: EVVTParams, omega_rad_s) -> np.ndarray:
    """The motor's torque on the carrier per carrier speed at a held command
    [N m s/rad, complex], -(torque) / wc: (K/R)(Kmotor(j w) + K) with the governor (35)
    (Lm = 0), K^2/R with the governor off (a held voltage)."""
    from ..analysis.lti import frequency_response
    from .analytic import governor

    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    K, R = p.motor.torque_constant, p.motor.resistance
    if p.governor.enabled:
        return K / R * (frequency_response(governor(p), w) + K)
    return np.full(w.shape, K * K / R, dtype=complex)


def sun_mobility(p: EVVTParams, omega_rad_s) -> np.ndarray:
    """The sun's driving-point mobility Y(j w) [rad/s per N m]: sun speed per torque
    applied to the sun, of the gear set linearised about a held phase
    (:func:`~evvt_mj.physics.gearset.gear_set_matrices`) with the motor at the carrier
    (:func:`motor_impedance`): Z(s) = s M + D + S / s + z e_c e_c^T, Y = b^T Z^-1 b,
    b = dth_s/dq."""
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    gs = gear_set_matrices(p)
    M, D, S, b, c = gs["M"], gs["D"], gs["S"], gs["sun"], gs["carrier"]
    out = np.empty(w.shape, dtype=complex)
    for i, (wi, z) in enumerate(zip(w, motor_impedance(p, w))):
        s = 1j * wi
        Z = s * M + D + S / s
        Z[c, c] += z
        out[i] = b @ np.linalg.solve(Z, b)
    return out


def cam_harmonics(p: EVVTParams, samples: int = 4096):
    """Harmonics of Fig. 5's cam torque per camshaft turn: orders m [-] and complex
    amplitudes T_m [N m], T(x) = T_f + Re sum_m T_m exp(i m 2 pi x / 720) at camshaft
    angles x [crank deg] (the phase shifts x, it does not change |T_m|); of the profile
    averaged over ``samples`` equal bins of one turn (each bin its exact mean,
    :func:`evvt_mj.physics.camtorque.cam_torque_mean`); only the orders present (4 cylinders:
    multiples of 4)."""
    from .camtorque import cam_torque_mean

    if not p.cam.enabled:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=complex)
    width = 720.0 / samples  # crank deg per bin
    t = cam_torque_mean(np.arange(samples) * width, width, p.cam)
    c = 2.0 * np.fft.rfft(t)[1 : samples // 2] / samples
    m = np.arange(1, samples // 2)
    keep = np.abs(c) > 1e-9 * np.abs(c).max()
    return m[keep], c[keep]


def ripple_load(p: EVVTParams, rpm: float, samples: int = 4096) -> float:
    """The cam ripple's mean load [N m on the sun] beyond the friction T_f at a held
    phase and ``rpm``: (1 / w0) sum_m |T_m|^2 / 2 Re Y(j m w0) (module docstring;
    :func:`cam_harmonics`, :func:`sun_mobility`), w0 = the camshaft speed [rad/s].
    Second order in the ripple, valid while the motion stays linear (the phase clear of
    the stops, the motor below its voltage limit)."""
    m, c = cam_harmonics(p, samples)
    if len(m) == 0:
        return 0.0
    w0 = rpm * math.pi / 60.0
    return float(np.sum(0.5 * np.abs(c) ** 2 * sun_mobility(p, m * w0).real) / w0)


def ripple_hold(p: EVVTParams, rpm: float, samples: int = 4096) -> dict:
    """Can the motor hold the phase at ``rpm`` against the cam torque's mean *and* its
    ripple's load (:func:`ripple_load`)?

    Returns
    -------
    dict
        ``ripple_load_nm`` [N m on the sun], ``hold_voltage_v`` the voltage that holds
        against T_f + that load [V] (:func:`evvt_mj.physics.governor.hold_voltage`, the carrier
        carrying k times it), ``friction_hold_voltage_v`` against T_f alone [V],
        ``limit_v`` the drive's limit at ``rpm`` [V] and ``headroom_v`` = limit - hold
        voltage [V]: below 0 the motor cannot hold the phase, which slides to the
        retard stop.
    """
    from .governor import hold_voltage

    w0 = rpm * math.pi / 60.0
    tf = p.cam.friction_torque if p.cam.enabled else 0.0
    dt = ripple_load(p, rpm, samples)
    v = hold_voltage(p, w0, tf + dt)
    lim = p.motor.drive_voltage_limit(w0)
    return {
        "ripple_load_nm": dt,
        "hold_voltage_v": v,
        "friction_hold_voltage_v": hold_voltage(p, w0, tf),
        "limit_v": lim,
        "headroom_v": lim - v,
    }
