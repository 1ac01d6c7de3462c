# evvt_mj.ident.markov: Markov and covariance parameters from data or a system (Sec. 6, Table 5).
"""Markov parameters and output covariance parameters, the inputs of the q-Markov COVER
realisation (53)-(54) (Sec. 6, Table 5).

Steps 1-2 of the identification (all discrete time, sample period ``dt`` [s], the fast
input grid; step 3, the realisation, is :mod:`evvt_mj.ident.cover`):

1. :func:`markov_from_data` - Markov parameters H0 .. H(n-1) of
   y(k) = sum_i H_i u(k - i) + noise by least-squares deconvolution (the main route),
   also when the output is sampled more slowly than the input (multirate, below);
   :func:`markov_from_periodic` - the correlation (circular deconvolution) estimate for
   one period of a periodic m-sequence / inverse PRBS input in periodic steady state;
   :func:`markov_parameters` - the exact ones of a state-space system.
2. :func:`covariance_parameters` - R_i = sum_j H(i+j) W H(j)', the output covariance
   for a white input of covariance W; :func:`output_covariance` - the sample estimate
   from output data.

Shapes: Markov parameters are always arrays of shape (n, p, m) (p outputs, m inputs);
1-D u / y are taken as one channel.  Signals are in whatever units the caller uses (the
Markov parameters carry units of y per unit of u).

**Multirate (Table 5: input every 5 ms, output every 20 ms or 30 ms).**  The paper extends
q-Markov COVER to unequal input and output rates; this project instead regresses the
*fast-rate* Markov parameters on the slow output samples that exist: row j of the
least-squares problem is y(k_j) = sum_i H_i u(k_j - i), k_j = ``y_index[j]`` the index of
the fast input sample at which output sample j was taken (every 4th or 6th sample, or any
event indices).  The result is the fast-rate impulse response, and the realisation step is
unchanged; it needs only that the number of output samples is at least n_markov * m and that
the input excites the regression (a PRBS or white input does; a single pulse does not).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ._checks import _int_ge, _markov_array, _signal, _ss_mats, _weight

__all__ = [
    "markov_from_data",
    "markov_from_periodic",
    "markov_parameters",
    "covariance_parameters",
    "output_covariance",
    "TRANSIENTS",
]

TRANSIENTS = ("zero", "skip", "periodic")


# ------------------------------------------------------------------ Markov parameters
def _regression(u, y, n_markov, y_index, transient):
    """Regressor Phi (rows, n*m), targets Y (rows, p), the fast indices of the rows."""
    n_markov = _int_ge("n_markov", n_markov, 2)
    if transient not in TRANSIENTS:
        raise ValueError(f"transient = {transient!r}: must be one of {list(TRANSIENTS)}")
    U = _signal("u", u)
    Y = _signal("y", y)
    N, m = U.shape
    if y_index is None:
        if Y.shape[0] != N:
            raise ValueError(
                f"len(y) = {Y.shape[0]}: must equal len(u) = {N} when y_index "
                "is not given (give y_index for multirate data)"
            )
        idx = np.arange(N)
    else:
        raw = np.asarray(y_index)
        if raw.ndim != 1 or not (
            np.issubdtype(raw.dtype, np.integer) or (raw.size and np.all(raw == np.round(raw)))
        ):
            raise ValueError(
                f"y_index: shape {raw.shape}, dtype {raw.dtype}: must be a 1-D "
                "array of integer fast-sample indices"
            )
        idx = raw.astype(np.int64)
        if idx.shape[0] != Y.shape[0]:
            raise ValueError(f"len(y_index) = {idx.shape[0]}: must equal len(y) = {Y.shape[0]}")
        if idx.size and (idx.min() < 0 or idx.max() >= N):
            raise ValueError(
                f"y_index: values {idx.min()}..{idx.max()}: must lie in "
                f"0..{N - 1} (indices of the input samples)"
            )
    if transient == "skip":
        keep = idx >= n_markov - 1
        idx, Y = idx[keep], Y[keep]
    unknowns = n_markov * m
    if idx.shape[0] < unknowns:
        what = (
            (f" (after transient='skip' dropped the rows before fast sample {n_markov - 1})")
            if transient == "skip"
            else ""
        )
        raise ValueError(
            f"data too short: {idx.shape[0]} usable output rows{what} for n_markov * "
            f"n_inputs = {n_markov} * {m} = {unknowns} unknowns; need at least {unknowns} "
            "rows: record more data or lower n_markov"
        )
    if transient == "periodic":
        if n_markov > N:
            raise ValueError(
                f"n_markov = {n_markov}: must be <= len(u) = {N} with transient='periodic'"
            )
        pad = U[N - (n_markov - 1) :] if n_markov > 1 else U[:0]
    else:
        pad = np.zeros((n_markov - 1, m))
    Up = np.concatenate([pad, U], axis=0)  # Up[k + n - 1] = u(k)
    win = np.lib.stride_tricks.sliding_window_view(Up, n_markov, axis=0)  # (N, m, n)
    rows = win[idx][:, :, ::-1]  # rows[j, c, i] = u(k_j - i, c)
    Phi = np.ascontiguousarray(rows.transpose(0, 2, 1)).reshape(idx.shape[0], unknowns)
    return Phi, Y, idx, U


def _solve(Phi, Y, U, n_markov):
    """Least squares y = Phi theta; returns theta and cond(Phi).

    Well-conditioned regressors (the case of PRBS / white inputs) are solved by the
    normal equations with a Cholesky factor, accepted when LAPACK's estimate of
    cond_1(Phi' Phi) is below 1e6 (error ~ cond eps ~ 1e-10; far cheaper than QR for
    Table 5 sizes).  Otherwise: QR and the SVD of the triangular factor, which also
    decides the rank (tolerance max(shape) eps sigma_max).  The condition number
    returned is sqrt of the estimate in the first case, exact (2-norm) in the second."""
    unknowns = Phi.shape[1]
    Gm = Phi.T @ Phi
    try:
        cf = sla.cho_factor(Gm, lower=False, check_finite=False)
        rcond, info = sla.lapack.dpocon(cf[0], float(np.abs(Gm).sum(axis=0).max()))
    except (np.linalg.LinAlgError, ValueError):
        rcond, info = 0.0, -1
    if info == 0 and rcond > 1e-6:
        theta = sla.cho_solve(cf, Phi.T @ Y, check_finite=False)
        return theta, float(np.sqrt(1.0 / rcond))
    Qf, Rf = np.linalg.qr(Phi)
    Us, sv, Vt = np.linalg.svd(Rf)
    tol = max(Phi.shape) * np.finfo(float).eps * sv[0]
    rank = int(np.count_nonzero(sv > tol))
    if rank < unknowns:
        const = np.all(np.ptp(U, axis=0) == 0)
        why = (
            "u is constant, which excites only the DC gain"
            if const
            else "the input is not persistently exciting of that order (too narrow-band, too "
            "short a period, or, with y_index, too few distinct regressor rows)"
        )
        raise ValueError(
            f"ill-posed: regressor rank = {rank} < {unknowns} unknowns (n_markov = "
            f"{n_markov}): {why}; use a PRBS / white-noise input or lower n_markov"
        )
    theta = Vt.T @ ((Us.T @ (Qf.T @ Y)) / sv[:, None])
    return theta, float(sv[0] / sv[-1])


def _theta_to_H(theta, n_markov, m):
    p = theta.shape[1]
    return theta.reshape(n_markov, m, p).transpose(0, 2, 1).copy()


def markov_from_data(u, y, n_markov, y_index=None, *, transient="zero"):
    """Least-squares Markov parameters H0 .. H(n_markov-1) from input/output data.

    Model: y(k) = sum_{i=0}^{n_markov-1} H_i u(k - i) + e(k) on the fast (input) grid.

    Parameters
    ----------
    u : array_like, shape (N,) or (N, m)
        Input samples on the fast grid (period dt, e.g. 5 ms).
    y : array_like, shape (Ny,) or (Ny, p)
        Output samples.  Without ``y_index`` Ny = N and y(k) is taken at u(k).
    n_markov : int
        Number of Markov parameters (>= 2); the impulse response should have decayed
        within n_markov fast samples (a longer response leaks into the residual).
    y_index : array_like of int, shape (Ny,), optional
        Multirate data: ``y_index[j]`` is the index of the fast input sample at which
        output sample j was taken (e.g. ``np.arange(0, N, 4)`` for a 20 ms output with
        a 5 ms input, or arbitrary event indices).  Only rows where an output exists
        enter the regression; the result is the *fast-rate* Markov parameters (the
        project's treatment of the multirate case of Table 5; see the module docstring).
    transient : {'zero', 'skip', 'periodic'}
        Rows that need u(k) for k < 0: ``'zero'`` takes u(k < 0) = 0 (exact for data that
        start from rest: the default); ``'skip'`` drops the rows with k < n_markov - 1
        (for data that do not start at rest; the transient still leaks in as noise);
        ``'periodic'`` takes u(k < 0) = u(k + N) (the record is a whole number of periods
        of a periodic input in periodic steady state).

    Returns
    -------
    H : ndarray, shape (n_markov, p, m)
        H[i] = H_i [units of y per unit of u].

    Raises
    ------
    ValueError
        n_markov < 2; mismatched lengths; non-finite data; fewer usable rows than the
        n_markov * m unknowns (the message says how many are needed); a rank-deficient
        regressor (a constant input, except as a step from rest with transient='zero',
        or a single pulse seen at a slow output rate).
    """
    Phi, Y, _, U = _regression(u, y, n_markov, y_index, transient)
    theta, _ = _solve(Phi, Y, U, n_markov)
    return _theta_to_H(theta, n_markov, U.shape[1])


def markov_from_periodic(u_period, y, n_markov):
    """Correlation (circular deconvolution) estimate for a periodic SISO input.

    For an input of period P in periodic steady state, y(k) = sum_{tau<P} g(tau) u(k - tau)
    circularly with g(tau) = sum_l h(tau + l P), so g = IDFT(Y/U): this is the
    cross-correlation estimate with the m-sequence bias removed exactly, and equals the
    bias-corrected formula H_tau = P/((P+1) a^2) [Ryu(tau) + sum_tau' Ryu(tau')] for an
    m-sequence of amplitude a.  The inverse PRBS (u(k + P/2) = -u(k)) has no power at the
    even harmonics; it is deconvolved over the half period with the anti-periodic kernel
    g(tau) = sum_l (-1)^l h(tau + l P/2) (odd harmonics only).  Both are exact when the
    impulse response has decayed within P (m-sequence) or P/2 (inverse PRBS) samples.

    Parameters
    ----------
    u_period : array_like, shape (P,)
        One period of the input (e.g. :func:`evvt_mj.ident.prbs.m_sequence` or
        :func:`evvt_mj.ident.prbs.inverse_prbs`).
    y : array_like, shape (L * P,)
        Output over L >= 1 whole periods, in periodic steady state (discard the start-up
        periods first); the periods are averaged, which reduces noise by sqrt(L).
    n_markov : int
        Number of parameters returned, 2 <= n_markov <= P (P/2 for an inverse PRBS).

    Returns
    -------
    H : ndarray, shape (n_markov, 1, 1)
    """
    n_markov = _int_ge("n_markov", n_markov, 2)
    u = _signal("u_period", u_period)
    yy = _signal("y", y)
    if u.shape[1] != 1 or yy.shape[1] != 1:
        raise ValueError("markov_from_periodic: SISO only (u_period and y must be 1-D)")
    u, yy = u[:, 0], yy[:, 0]
    P = u.shape[0]
    if yy.shape[0] < P or yy.shape[0] % P:
        raise ValueError(
            f"len(y) = {yy.shape[0]}: must be a whole number (>= 1) of periods len(u_period) = {P}"
        )
    ybar = yy.reshape(-1, P).mean(axis=0)
    Uf = np.fft.fft(u)
    if np.all(np.abs(Uf) > 1e-9 * np.abs(Uf).max()):
        if n_markov > P:
            raise ValueError(f"n_markov = {n_markov}: must be <= the period {P}")
        g = np.fft.ifft(np.fft.fft(ybar) / Uf).real
        return g[:n_markov, None, None]
    half = P // 2
    if P % 2 == 0 and np.allclose(u[half:], -u[:half], rtol=0, atol=1e-12 * np.abs(u).max()):
        if n_markov > half:
            raise ValueError(
                f"n_markov = {n_markov}: must be <= half the period {half} for "
                "an anti-periodic (inverse PRBS) input"
            )
        w = np.exp(-1j * np.pi * np.arange(half) / half)
        Ut = np.fft.fft(u[:half] * w)
        if np.all(np.abs(Ut) > 1e-9 * np.abs(Ut).max()):
            g = np.fft.ifft(np.fft.fft(ybar[:half] * w) / Ut) / w
            return g.real[:n_markov, None, None]
    raise ValueError(
        "u_period: its DFT vanishes at some harmonics, so it does not excite "
        "every frequency of the period; use an m-sequence or inverse PRBS"
    )


def markov_parameters(sys, n):
    """Markov parameters of a discrete state-space system: H0 = D, Hi = C A^(i-1) B.

    Parameters
    ----------
    sys : control.StateSpace (or anything with A, B, C, D)
    n : int
        Number of parameters (>= 1).

    Returns
    -------
    ndarray, shape (n, p, m)
    """
    n = _int_ge("n", n, 1)
    A, B, C, D = _ss_mats(sys)
    H = np.empty((n,) + D.shape)
    H[0] = D
    X = B
    for i in range(1, n):
        H[i] = C @ X
        X = A @ X
    return H


# ------------------------------------------------------------ covariance parameters
def covariance_parameters(H, W=1.0, q=None):
    """Output covariance parameters R_i = sum_j H(i+j) W H(j)', i = 0 .. q-1.

    R_i = E[y(k+i) y(k)'] for y = sum_i H_i u(k - i) with a white input of covariance W;
    the sum is over the given parameters (H_k = 0 for k >= len(H)).

    Parameters
    ----------
    H : array_like, shape (n,) or (n, p, m)
    W : float or array_like (m, m)
        Input covariance (positive definite) [units of u squared].
    q : int, optional
        Number of covariance parameters, 1 <= q <= n (default n).

    Returns
    -------
    R : ndarray, shape (q, p, p)
    """
    H = _markov_array(H)
    n, p, m = H.shape
    q = n if q is None else _int_ge("q", q, 1)
    if q > n:
        raise ValueError(f"q = {q}: must be <= len(H) = {n}")
    W = _weight(W, m)
    HW = H @ W  # (n, p, m)
    R = np.empty((q, p, p))
    for i in range(q):
        R[i] = np.einsum("jab,jcb->ac", HW[i:], H[: n - i])
    return R


def output_covariance(y, q):
    """Sample output covariance R_i = (1/N) sum_k y(k+i) y(k)', i = 0 .. q-1 (biased
    estimator, mean removed), for :func:`qmarkov_cover` (``R=``) with a white input.

    Returns
    -------
    R : ndarray, shape (q, p, p)
    """
    Y = _signal("y", y)
    N = Y.shape[0]
    q = _int_ge("q", q, 1)
    if q > N:
        raise ValueError(f"q = {q}: must be <= len(y) = {N}")
    Y = Y - Y.mean(axis=0)
    return np.stack([Y[i:].T @ Y[: N - i] / N for i in range(q)])
