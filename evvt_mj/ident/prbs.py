# evvt_mj.ident.prbs: m-sequences and the inverse PRBS of eqs. (45)-(52).
"""Pseudo-random binary excitation for identification (Sec. 6).

* :func:`m_sequence` - a maximal-length sequence of order n (period m = 2^n - 1) from a
  Fibonacci linear feedback shift register, all-ones start, feedback = XOR of the tapped
  stages; bit b maps to the level a (1 - 2 b).
* :func:`inverse_prbs` - eqs. (45)-(51): b'(k) = b(k mod m) XOR (k mod 2) over
  k = 0 .. 2m - 1; period 2m, zero mean, u(k) = -u(k + m), and the circular
  autocorrelation of (52): R(0) = a^2, R(m) = -a^2, R(even) = -a^2/m, R(odd) = a^2/m.

Taps (stage numbers 1..n) are primitive ones checked by the period test; the paper's
Table 4 lists taps in its own convention, and any primitive polynomial of an order has
the same correlation properties.
"""

from __future__ import annotations

import numpy as np

__all__ = ["TAPS", "m_sequence", "inverse_prbs", "circular_autocorrelation"]

#: Maximal taps by order (stage numbers 1..n of the Fibonacci register).
TAPS = {
    6: (1, 6),
    7: (1, 7),
    8: (1, 2, 7, 8),
    9: (4, 9),
    10: (3, 10),
    11: (9, 11),
    12: (6, 8, 11, 12),
    13: (9, 10, 12, 13),
}


def _check(order, amplitude):
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order not in TAPS:
        raise ValueError(f"order = {order!r}: must be an integer in {min(TAPS)}..{max(TAPS)}")
    if not (isinstance(amplitude, (int, float)) and np.isfinite(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude = {amplitude!r}: must be a finite number > 0")


def _bits(order: int) -> np.ndarray:
    taps = [t - 1 for t in TAPS[order]]
    reg = [1] * order
    m = 2**order - 1
    out = np.empty(m, dtype=np.uint8)
    for k in range(m):
        out[k] = reg[-1]
        fb = 0
        for t in taps:
            fb ^= reg[t]
        reg = [fb] + reg[:-1]
    return out


def m_sequence(order: int, amplitude: float = 1.0) -> np.ndarray:
    """One period (2^order - 1 samples) of the m-sequence, levels +-amplitude."""
    _check(order, amplitude)
    return amplitude * (1.0 - 2.0 * _bits(order))


def inverse_prbs(order: int, amplitude: float = 1.0) -> np.ndarray:
    """One period (2 (2^order - 1) samples) of the inverse PRBS of eqs. (45)-(51),
    levels +-amplitude."""
    _check(order, amplitude)
    b = _bits(order)
    m = len(b)
    k = np.arange(2 * m)
    return amplitude * (1.0 - 2.0 * (b[k % m] ^ (k % 2)).astype(float))


def circular_autocorrelation(u) -> np.ndarray:
    """R(tau) = (1/N) sum_k u(k) u((k + tau) mod N), tau = 0 .. N-1 (one period)."""
    u = np.asarray(u, dtype=float)
    f = np.fft.rfft(u)
    return np.fft.irfft(f * np.conj(f), n=len(u)) / len(u)
