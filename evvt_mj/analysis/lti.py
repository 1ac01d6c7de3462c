# evvt_mj.analysis.lti: small helpers on SISO LTI models shared by identification, studies and the CLI.
"""Helpers on single-input single-output linear models (python-control objects).

One implementation each of what the identification, the OCC study, the bench report
and the command line need: a frequency response, the largest Bode difference of two
models, a readable summary (poles, zeros, gains), the inverse bilinear map, and the
removal of round-off numerator terms left by a state-space conversion.  Frequencies are
rad/s; a model keeps whatever units its caller gave it.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

__all__ = [
    "frequency_response",
    "response_difference",
    "bode_difference",
    "describe_tf",
    "d2c_tustin",
    "clean_tf",
]


def frequency_response(sys, omega) -> np.ndarray:
    """Complex response of the SISO continuous model ``sys`` (transfer function or state
    space) at ``omega`` [rad/s]."""
    w = np.asarray(omega, dtype=float)
    return np.asarray(sys.horner(1j * w), dtype=complex)[0, 0]


def response_difference(h, h_ref):
    """Bode differences of the complex response ``h`` against ``h_ref`` at each frequency:
    (|20 log10 |h / h_ref|| [dB], |angle(h / h_ref)| [deg], wrapped to +-180) as arrays."""
    r = np.asarray(h, dtype=complex) / np.asarray(h_ref, dtype=complex)
    return np.abs(20.0 * np.log10(np.abs(r))), np.abs(np.degrees(np.angle(r)))


def bode_difference(sys, target, omega):
    """Largest Bode differences of SISO ``sys`` against ``target`` over ``omega``.

    Parameters
    ----------
    sys, target : control.LTI
        Continuous-time SISO systems.
    omega : array
        Frequencies [rad/s].

    Returns
    -------
    max_mag_db : float
        max |20 log10 |sys| - 20 log10 |target|| [dB].
    max_phase_deg : float
        max |angle(sys / target)| [deg], wrapped to +-180.
    """
    db, deg = response_difference(frequency_response(sys, omega), frequency_response(target, omega))
    return float(np.max(db)), float(np.max(deg))


def d2c_tustin(sys) -> ct.TransferFunction:
    """Continuous-time equivalent of a discrete SISO system by the inverse bilinear map
    z = (1 + s T/2) / (1 - s T/2) [same units].

    Unlike the zero-order-hold inverse it exists for poles on the negative real axis
    (the sampled loop's fast modes); for the slow poles of interest (|s| T << 1) the two
    agree to (|s| T)^2 / 12 (0.03 % at 11 rad/s and 5 ms)."""
    tf = ct.tf(sys)
    T = float(tf.dt)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    n = max(len(num), len(den)) - 1
    P = np.polynomial.polynomial
    plus, minus = np.array([1.0, T / 2]), np.array([1.0, -T / 2])  # ascending powers of s

    def sub(c):  # c: descending powers of z, degree <= n
        c = np.concatenate([np.zeros(n + 1 - len(c)), c])[::-1]  # ascending, length n+1
        out = np.zeros(n + 1)
        for k, ck in enumerate(c):
            term = P.polymul(P.polypow(plus, k), P.polypow(minus, n - k))
            out[: len(term)] += ck * term
        return out[::-1]  # descending powers of s

    nc, dc = sub(num), sub(den)
    nc = np.trim_zeros(np.where(np.abs(nc) < 1e-14 * np.max(np.abs(nc)), 0.0, nc), "f")
    return ct.tf(nc / dc[0], dc / dc[0])


def describe_tf(sys) -> dict:
    """Poles, zeros, gains and coefficients of a SISO continuous system, for reports.

    ``dc_gain`` is the value at s = 0 (inf with an integrator); ``velocity_gain`` is
    lim s G(s) for a system with one integrator (else NaN)."""
    tf = ct.tf(sys)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    num = num / den[0]
    den = den / den[0]
    poles, zeros = np.roots(den), np.roots(num) if len(num) > 1 else np.array([])
    dc = num[-1] / den[-1] if den[-1] != 0 else math.inf
    vel = num[-1] / den[-2] if abs(den[-1]) < 1e-9 * np.max(np.abs(den)) else math.nan
    srt = lambda z: sorted((complex(v) for v in z), key=lambda c: (abs(c), c.imag))  # noqa: E731
    return {
        "num": num.tolist(),
        "den": den.tolist(),
        "poles": [[c.real, c.imag] for c in srt(poles)],
        "zeros": [[c.real, c.imag] for c in srt(zeros)],
        "dc_gain": float(dc),
        "velocity_gain": float(vel),
    }


def clean_tf(sys) -> ct.TransferFunction:
    """``sys`` as a transfer function without the round-off leading numerator terms of a
    state-space conversion (|c| < 1e-9 max |num|), which would show as zeros near infinity."""
    tf = ct.tf(sys)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    if np.any(num):
        small = np.abs(num) < 1e-9 * np.max(np.abs(num))
        k = int(np.argmin(small))  # first significant coefficient
        num = num[k:]
    return ct.tf(num, den)
