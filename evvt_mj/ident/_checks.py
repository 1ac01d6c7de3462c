# evvt_mj.ident._checks: argument checks shared by the q-Markov modules (private).
"""Argument checks and conversions shared by :mod:`evvt_mj.ident.markov`,
:mod:`evvt_mj.ident.cover` and :mod:`evvt_mj.ident.reduction`.

Every check raises ``ValueError`` naming the argument, its value and the rule.
"""

from __future__ import annotations

import numpy as np

from ..params.fields import check_number


def _int_ge(name, v, lo):
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ValueError(f"{name} = {v!r}: must be an integer >= {lo}")
    return int(v)


def _positive(name, v):
    return check_number(name, v, positive=True)


def _signal(name, x):
    """Signal as a 2-D float array (samples, channels)."""
    a = np.asarray(x, dtype=float)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] == 0:
        raise ValueError(f"{name}: shape {np.shape(x)} must be (samples,) or (samples, channels)")
    bad = int(np.count_nonzero(~np.isfinite(a)))
    if bad:
        raise ValueError(f"{name}: {bad} non-finite value(s) (NaN/inf); must be finite")
    return a


def _markov_array(H):
    """Markov parameters as (n, p, m); a 1-D array is a SISO sequence."""
    a = np.asarray(H, dtype=float)
    if a.ndim == 1:
        a = a[:, None, None]
    if a.ndim != 3 or a.shape[0] == 0 or a.shape[1] == 0 or a.shape[2] == 0:
        raise ValueError(f"H: shape {np.shape(H)} must be (n,) or (n, p, m)")
    if not np.all(np.isfinite(a)):
        raise ValueError("H: contains non-finite values; must be finite")
    return a


def _weight(W, m):
    """Input covariance as an (m, m) symmetric PSD matrix."""
    w = np.asarray(W, dtype=float)
    if w.ndim == 0:
        w = float(w) * np.eye(m)
    if w.shape != (m, m) or not np.all(np.isfinite(w)):
        raise ValueError(f"W: shape {np.shape(W)} must be a scalar or ({m}, {m}), finite")
    if not np.allclose(w, w.T, rtol=1e-12, atol=0.0):
        raise ValueError("W: must be symmetric")
    ev = np.linalg.eigvalsh(w)
    if ev.min() <= 0:
        raise ValueError(f"W: smallest eigenvalue {ev.min():.3g}: must be positive definite")
    return w


def _dt(dt):
    return _positive("dt", dt)


def _ss_mats(sys):
    A, B, C, D = (np.atleast_2d(np.asarray(M, dtype=float)) for M in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0] if A.size else 0
    if n == 0:
        A = np.zeros((0, 0))
        B = np.zeros((0, D.shape[1]))
        C = np.zeros((D.shape[0], 0))
    return A, B, C, D
