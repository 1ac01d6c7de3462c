# evvt_mj.analysis.response: step and sinusoid measures of a recorded response.
"""Measures of a sampled response ``y(t)``: the 10-90 % rise time, overshoot and 2 %
settling time of a step, the least-squares sinusoid at a known frequency (amplitude
ratio and lag of a sine response), and the natural frequency and damping ratio of a
ring-down (a decaying oscillation).

Plain functions of time [s] and signal arrays, so they serve the bench study
(:mod:`evvt_mj.studies.oilstudy`, :mod:`evvt_mj.studies.benchstudy`) and the sweep
metrics (:mod:`evvt_mj.sim.metrics`) alike.  Between samples the signal is taken as
linear (crossings are interpolated).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["rise_time", "overshoot", "settling_time", "fit_sinusoid", "fit_ringdown"]


def _after(t, y, t_step):
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    m = t >= t_step
    return t[m], y[m]


def rise_time(
    t, y, y0: float, y1: float, t_step: float = 0.0, low: float = 0.1, high: float = 0.9
) -> float:
    """10-90 % rise time [s] of a step from ``y0`` to ``y1`` applied at ``t_step`` [s].

    The crossings of y0 + low (y1 - y0) and y0 + high (y1 - y0) after ``t_step`` are
    located by linear interpolation between samples.  NaN if either is not reached.
    """
    t, y = _after(t, y, t_step)
    y = (y - y0) / (y1 - y0)

    def cross(level):
        i = np.flatnonzero((y[:-1] < level) & (y[1:] >= level))
        if len(i) == 0:
            return math.nan
        i = i[0]
        return t[i] + (level - y[i]) / (y[i + 1] - y[i]) * (t[i + 1] - t[i])

    return cross(high) - cross(low)


def overshoot(t, y, y0: float, y1: float, t_step: float = 0.0) -> float:
    """Overshoot [-] of a step from ``y0`` to ``y1`` at ``t_step`` [s]: the largest
    excursion of ``y`` beyond ``y1`` (in the step's direction) after ``t_step``, as a
    fraction of the step ``|y1 - y0|``; 0 if it never passes ``y1``, NaN without
    samples after ``t_step``."""
    t, y = _after(t, y, t_step)
    if len(y) == 0:
        return math.nan
    return max(0.0, float(np.max((y - y1) / (y1 - y0))))


def settling_time(t, y, y0: float, y1: float, t_step: float = 0.0, band: float = 0.02) -> float:
    """Settling time [s] after ``t_step`` [s] of a step from ``y0`` to ``y1``: from the
    step to the first sample from which ``y`` stays within ``band`` x ``|y1 - y0|`` of
    ``y1`` to the end of the record.  NaN if the last sample is outside the band (not
    settled within the record)."""
    t, y = _after(t, y, t_step)
    out = np.abs(y - y1) > band * abs(y1 - y0)
    if len(y) == 0 or out[-1]:
        return math.nan
    i = np.flatnonzero(out)
    k = 0 if len(i) == 0 else int(i[-1]) + 1
    return float(t[k] - t_step)


def fit_sinusoid(t, y, freq_hz: float):
    """Least-squares a sin(w t) + b cos(w t) + c; returns (amplitude, phase [rad], c)
    with y ~ amplitude sin(w t + phase) + c."""
    w = 2 * np.pi * freq_hz
    X = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (a, b, c), *_ = np.linalg.lstsq(X, y, rcond=None)
    return float(np.hypot(a, b)), float(np.arctan2(b, a)), float(c)


def fit_ringdown(t, y) -> dict:
    """Natural frequency and damping of a decaying oscillation ``y(t)`` about a slowly
    drifting level: the least-squares fit of
    y = a + b t + exp(-sigma t) (c cos(wd t) + d sin(wd t)), t from the first sample.

    The starting frequency comes from the signal's own crossings of its level and drift
    (a straight line fitted to its later half; nothing from outside); the fit then
    refines every parameter (:func:`scipy.optimize.least_squares`).

    Returns
    -------
    dict
        ``omega_rad_s`` the undamped natural frequency sqrt(sigma^2 + wd^2) [rad/s],
        ``zeta`` the damping ratio sigma / omega [-], ``offset`` a (y's level at the
        first sample, without the oscillation) and ``drift`` b [y's unit per s],
        ``residual`` the fit's RMS residual [y's unit].  ValueError if ``y`` does not
        oscillate (fewer than 4 crossings of its mean).
    """
    from scipy.optimize import least_squares

    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    t = t - t[0]
    n = len(y)
    half = slice(n // 2, None)  # the level and drift, from the late half
    b0, a0 = np.polyfit(t[half], y[half], 1) if n >= 4 else (0.0, float(np.mean(y)))
    s = np.sign(y - (a0 + b0 * t))
    i = np.flatnonzero(s[:-1] * s[1:] < 0)
    if len(i) < 4:
        raise ValueError(f"fit_ringdown: y does not oscillate ({len(i)} crossings of its mean)")
    wd0 = math.pi / float(np.mean(np.diff(t[i[:8]])))
    level = a0

    def f(q):
        a, b, sig, c, d, wd = q
        e = np.exp(-sig * t)
        return a + b * t + e * (c * np.cos(wd * t) + d * np.sin(wd * t)) - y

    r = least_squares(
        f,
        [level, b0, 0.05 * wd0, y[0] - level, 0.0, wd0],
        x_scale="jac",
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
    )
    a, b, sig, _, _, wd = r.x
    w = math.hypot(sig, wd)
    return {
        "omega_rad_s": w,
        "zeta": sig / w,
        "offset": float(a),
        "drift": float(b),
        "residual": float(np.sqrt(np.mean(r.fun**2))),
    }
