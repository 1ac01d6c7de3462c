# evvt_mj.ident.cover: q-Markov COVER identification, eqs. (43)-(44), (53)-(54), Table 5.
"""Identification of discrete-time linear models by q-Markov COVER (Sec. 6, Table 5).

Pipeline (all discrete time, sample period ``dt`` [s], the fast input grid):

1. :func:`markov_from_data` - Markov parameters H0 .. H(n-1) of
   y(k) = sum_i H_i u(k - i) + noise by least-squares deconvolution (the main route),
   also when the output is sampled more slowly than the input (multirate, below);
   :func:`markov_from_periodic` - the correlation (circular deconvolution) estimate for
   one period of a periodic m-sequence / inverse PRBS input in periodic steady state.
2. :func:`covariance_parameters` - R_i = sum_j H(i+j) W H(j)', the output covariance
   for a white input of covariance W.
3. :func:`qmarkov_cover` - a state-space model that matches the first q Markov and
   covariance parameters (the q-Markov COVER of Williamson & Skelton 1989, Liu & Skelton
   1993): D_q = R_q - H_q (I_q kron W) H_q' (= O_q X O_q', rank n), factor, read C, A, B, D.
4. :func:`identify` - 1 + 3 in one call.
5. :func:`indirect_closed_loop` - eq. (44): the plant G = H (I - H)^-1 K^-1 from the
   identified closed loop H (r -> y, u = K (r - y)), then reduced by
   :func:`balanced_truncation` (written here: ``control.balred``/``minreal``/``gram`` need
   slycot, which this project does not require).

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

**Q-identifiability and least squares.**  When R is computed from the (estimated) Markov
parameters, as :func:`identify` does, D_q equals the Gram matrix of the block Hankel matrix
of H1, H2, ... (weighted by I kron W) and is positive semidefinite by construction; with noisy H it has full rank
and the order is chosen from its eigenvalues (:func:`select_order`).  A and B are then the
least-squares fits of the shift and Markov equations (pseudo-inverses): the paper's "least
squares when not q-identifiable".  Covariance parameters measured from output data
(``R=`` argument, e.g. :func:`output_covariance`) can make D_q indefinite: its symmetric
part is factored, and if the retained eigenvalues do not dominate the negative ones the
realisation falls back to the Hankel (Ho-Kalman / ERA) realisation from the Markov
parameters alone; :attr:`QMarkovResult.method` says which was used.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import control as ct
import numpy as np
import scipy.linalg as sla

__all__ = ["QMarkovResult", "markov_from_data", "markov_from_periodic", "markov_parameters",
           "covariance_parameters", "output_covariance", "select_order", "qmarkov_cover",
           "identify", "balanced_truncation", "indirect_closed_loop"]

#: Relative floor of the singular values used by :func:`select_order` (below it = zero).
SV_FLOOR = 1e-14

TRANSIENTS = ("zero", "skip", "periodic")


# --------------------------------------------------------------------------- checks
def _int_ge(name, v, lo):
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
        raise ValueError(f"{name} = {v!r}: must be an integer >= {lo}")
    return int(v)


def _positive(name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) \
            or not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name} = {v!r}: must be a finite number > 0")
    return float(v)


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
            raise ValueError(f"len(y) = {Y.shape[0]}: must equal len(u) = {N} when y_index "
                             "is not given (give y_index for multirate data)")
        idx = np.arange(N)
    else:
        raw = np.asarray(y_index)
        if raw.ndim != 1 or not (np.issubdtype(raw.dtype, np.integer)
                                 or (raw.size and np.all(raw == np.round(raw)))):
            raise ValueError(f"y_index: shape {raw.shape}, dtype {raw.dtype}: must be a 1-D "
                             "array of integer fast-sample indices")
        idx = raw.astype(np.int64)
        if idx.shape[0] != Y.shape[0]:
            raise ValueError(f"len(y_index) = {idx.shape[0]}: must equal len(y) = {Y.shape[0]}")
        if idx.size and (idx.min() < 0 or idx.max() >= N):
            raise ValueError(f"y_index: values {idx.min()}..{idx.max()}: must lie in "
                             f"0..{N - 1} (indices of the input samples)")
    if transient == "skip":
        keep = idx >= n_markov - 1
        idx, Y = idx[keep], Y[keep]
    unknowns = n_markov * m
    if idx.shape[0] < unknowns:
        what = (" (after transient='skip' dropped the rows before fast sample "
                f"{n_markov - 1})") if transient == "skip" else ""
        raise ValueError(
            f"data too short: {idx.shape[0]} usable output rows{what} for n_markov * "
            f"n_inputs = {n_markov} * {m} = {unknowns} unknowns; need at least {unknowns} "
            "rows: record more data or lower n_markov")
    if transient == "periodic":
        if n_markov > N:
            raise ValueError(f"n_markov = {n_markov}: must be <= len(u) = {N} with "
                             "transient='periodic'")
        pad = U[N - (n_markov - 1):] if n_markov > 1 else U[:0]
    else:
        pad = np.zeros((n_markov - 1, m))
    Up = np.concatenate([pad, U], axis=0)          # Up[k + n - 1] = u(k)
    win = np.lib.stride_tricks.sliding_window_view(Up, n_markov, axis=0)  # (N, m, n)
    rows = win[idx][:, :, ::-1]                    # rows[j, c, i] = u(k_j - i, c)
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
        why = ("u is constant, which excites only the DC gain" if const else
               "the input is not persistently exciting of that order (too narrow-band, too "
               "short a period, or, with y_index, too few distinct regressor rows)")
        raise ValueError(
            f"ill-posed: regressor rank = {rank} < {unknowns} unknowns (n_markov = "
            f"{n_markov}): {why}; use a PRBS / white-noise input or lower n_markov")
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
        raise ValueError(f"len(y) = {yy.shape[0]}: must be a whole number (>= 1) of periods "
                         f"len(u_period) = {P}")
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
            raise ValueError(f"n_markov = {n_markov}: must be <= half the period {half} for "
                             "an anti-periodic (inverse PRBS) input")
        w = np.exp(-1j * np.pi * np.arange(half) / half)
        Ut = np.fft.fft(u[:half] * w)
        if np.all(np.abs(Ut) > 1e-9 * np.abs(Ut).max()):
            g = np.fft.ifft(np.fft.fft(ybar[:half] * w) / Ut) / w
            return g.real[:n_markov, None, None]
    raise ValueError("u_period: its DFT vanishes at some harmonics, so it does not excite "
                     "every frequency of the period; use an m-sequence or inverse PRBS")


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
    HW = H @ W                                       # (n, p, m)
    R = np.empty((q, p, p))
    for i in range(q):
        R[i] = np.einsum("jab,jcb->ac", HW[i:], H[:n - i])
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
    return np.stack([Y[i:].T @ Y[:N - i] / N for i in range(q)])


# ------------------------------------------------------------------ realisation
def select_order(singular_values, max_order=None, floor=SV_FLOOR):
    """Model order at the largest gap of the log singular values.

    Rule (deterministic): s = the singular values in descending order, negative values
    (indefinite D_q) set to zero, then raised to the floor ``floor * s[0]``; the order is
    the n in 1 .. max_order maximising log(s[n-1] / s[n]); ties go to the smallest n.
    With exact data the values beyond the true order sit at the rounding level, so the
    gap there is many decades wide.

    Parameters
    ----------
    singular_values : array_like, 1-D, length >= 2
    max_order : int, optional
        Largest admissible order (default len - 1).
    floor : float
        Relative floor (default :data:`SV_FLOOR` = 1e-14).

    Returns
    -------
    int
    """
    s = np.sort(np.asarray(singular_values, dtype=float).ravel())[::-1]
    if s.size < 2:
        raise ValueError(f"singular_values: {s.size} value(s): need at least 2 to find a gap")
    if not s[0] > 0:
        raise ValueError("singular_values: the largest is not > 0: the Markov parameters "
                         "carry no dynamics (all zero?)")
    kmax = s.size - 1 if max_order is None else min(_int_ge("max_order", max_order, 1), s.size - 1)
    s = np.maximum(s, floor * s[0])
    gaps = np.log(s[:kmax] / s[1:kmax + 1])
    return int(np.argmax(gaps)) + 1


@dataclass(frozen=True)
class QMarkovResult:
    """Result of :func:`qmarkov_cover` / :func:`identify`.

    Attributes
    ----------
    sys : control.StateSpace
        Identified model x(k+1) = A x + B u, y = C x + D u with sample period ``dt``.
    singular_values : ndarray
        Eigenvalues of the symmetric part of D_q in descending order (method 'cover';
        equal to its singular values when D_q is PSD, negative entries show
        indefiniteness), or the Hankel singular values (method 'era').
    order : int
        Number of states.
    q : int
        Number of Markov / covariance parameters matched (block rows of D_q).
    method : str
        'cover' (q-Markov COVER) or 'era' (Hankel realisation from the Markov parameters).
    order_rule : str
        'n_states' (given) or 'gap' (:func:`select_order`).
    psd_defect : float
        max(0, -min eigenvalue of D_q) / max eigenvalue (rounding level when R comes
        from H; NaN when method='era' was requested and D_q was not formed).
    W : ndarray
        Input covariance used in D_q.
    markov : ndarray, shape (n_markov, p, m)
        Markov parameters realised (estimated ones for :func:`identify`).
    residual_rms : ndarray or None
        :func:`identify` only: rms of y - sum_i H_i u(k - i) over the regression rows, per
        output [units of y].
    residual_ratio : float or None
        :func:`identify` only: ||residual|| / ||y|| over the rows.
    n_rows : int or None
        :func:`identify` only: number of regression rows (output samples used).
    regressor_condition : float or None
        :func:`identify` only: condition number of the regressor.
    """

    sys: ct.StateSpace
    singular_values: np.ndarray
    order: int
    q: int
    method: str
    order_rule: str
    psd_defect: float
    W: np.ndarray
    markov: np.ndarray
    residual_rms: np.ndarray | None = None
    residual_ratio: float | None = None
    n_rows: int | None = None
    regressor_condition: float | None = None


def _block_toeplitz(blocks, lower_only):
    """Block (a, b) = blocks[a - b] for a >= b; blocks[b - a]' above (or 0 if lower_only)."""
    q, r, c = blocks.shape
    i = np.arange(q)
    d = i[:, None] - i[None, :]
    low = blocks[np.abs(d)]                           # (q, q, r, c)
    if lower_only:
        low = np.where((d >= 0)[:, :, None, None], low, 0.0)
    else:
        low = np.where((d >= 0)[:, :, None, None], low, np.swapaxes(low, 2, 3))
    return low.transpose(0, 2, 1, 3).reshape(q * r, q * c)


def _cover_matrices(H, W, q, R):
    Rq = _block_toeplitz(R[:q], lower_only=False)
    Hq = _block_toeplitz(H[:q], lower_only=True)
    HW = _block_toeplitz(H[:q] @ W, lower_only=True)
    Dq = Rq - HW @ Hq.T
    return 0.5 * (Dq + Dq.T)


def _shift_solve(P, p):
    """A from P[p:] = P[:-p] A (least squares)."""
    return np.linalg.lstsq(P[:-p], P[p:], rcond=None)[0]


def qmarkov_cover(H, n_states=None, W=1.0, q=None, dt=1.0, *, R=None, method="auto"):
    """q-Markov COVER realisation from Markov (and covariance) parameters.

    D_q = R_q - H_q (I_q kron W) H_q' with R_q the symmetric block-Toeplitz matrix of
    R0 .. R(q-1) and H_q the block lower-triangular Toeplitz matrix of H0 .. H(q-1);
    D_q = O_q X O_q' for the true system (X its state covariance).  With the eigen-
    decomposition D_q = U S U' and P_q = U_n S_n^(1/2):
    C = P_q[0:p], A = pinv(P_q[0:(q-1)p]) P_q[p:qp], B = pinv(P_q[0:(q-1)p]) [H1; ...;
    H(q-1)], D = H0.  On exact data of order n <= (q-1) p the model reproduces the first q
    Markov and covariance parameters; otherwise A and B are least-squares fits.

    Parameters
    ----------
    H : array_like, shape (n_markov,) or (n_markov, p, m)
        Markov parameters H0 ...; at least 2.
    n_states : int, optional
        Model order; default: :func:`select_order` on the singular values (largest gap of
        the log singular values), at most (q-1) p.
    W : float or array_like (m, m)
        Input covariance for the covariance parameters (default 1: the choice scales the
        state coordinates only, when R is computed from H).
    q : int, optional
        Block rows, 2 <= q <= n_markov; default n_markov // 2.  With R computed from H,
        block row a of D_q uses H_(a+1) .. H_(n_markov-1) only (the impulse response is
        taken as zero beyond), so q well below n_markov keeps that truncation out of the
        realised modes.
    dt : float
        Sample period [s] of the returned system.
    R : array_like (q', p, p), optional
        Covariance parameters measured from data (q' >= q); default
        :func:`covariance_parameters` (H, W, q).
    method : {'auto', 'cover', 'era'}
        'cover' always uses D_q (its symmetric part, negative eigenvalues dropped);
        'era' the Hankel realisation of H1 .. H(n_markov-1) (q block rows); 'auto' uses
        'cover' unless D_q is indefinite with a negative eigenvalue at least as large as
        the smallest retained one, then 'era'.

    Returns
    -------
    QMarkovResult
    """
    H = _markov_array(H)
    n, p, m = H.shape
    if n < 2:
        raise ValueError(f"len(H) = {n}: must be >= 2 Markov parameters")
    dt = _dt(dt)
    q = max(2, n // 2) if q is None else _int_ge("q", q, 2)
    if q > n:
        raise ValueError(f"q = {q}: must be <= len(H) = {n}")
    if method not in ("auto", "cover", "era"):
        raise ValueError(f"method = {method!r}: must be 'auto', 'cover' or 'era'")
    W = _weight(W, m)
    max_order = (q - 1) * p
    if n_states is not None:
        n_states = _int_ge("n_states", n_states, 1)
        if n_states > max_order:
            raise ValueError(f"n_states = {n_states}: must be <= (q - 1) * p = {max_order} "
                             f"(q = {q}); raise q")
    if R is None:
        Rm = covariance_parameters(H, W, q)
    else:
        Rm = np.asarray(R, dtype=float)
        if Rm.ndim == 1 and p == 1:
            Rm = Rm[:, None, None]
        if Rm.ndim != 3 or Rm.shape[1:] != (p, p) or Rm.shape[0] < q:
            raise ValueError(f"R: shape {np.shape(R)} must be (>= q = {q}, {p}, {p})")
        if not np.all(np.isfinite(Rm)):
            raise ValueError("R: contains non-finite values; must be finite")

    use = method
    lam = None
    if method in ("auto", "cover"):
        Dq = _cover_matrices(H, W, q, Rm)
        lam, V = np.linalg.eigh(Dq)
        lam, V = lam[::-1], V[:, ::-1]
        if not lam[0] > 0:
            raise ValueError("D_q has no positive eigenvalue: the parameters carry no "
                             "dynamics (all-zero H, or R inconsistent with H)")
        order = n_states if n_states is not None else select_order(lam, max_order)
        neg = max(0.0, -lam[-1])
        if method == "auto" and (lam[order - 1] <= neg):
            use = "era"
        else:
            use = "cover"
    psd_defect = math.nan if lam is None else float(max(0.0, -lam[-1]) / lam[0])

    if use == "cover":
        s = np.clip(lam[:order], 0.0, None)
        Pq = V[:, :order] * np.sqrt(s)
        C = Pq[:p]
        P1 = Pq[:-p]
        A = _shift_solve(Pq, p)
        B = np.linalg.lstsq(P1, H[1:q].reshape((q - 1) * p, m), rcond=None)[0]
        sv = lam
    else:
        cols = n - q
        if cols < 1:
            raise ValueError(f"q = {q}: must be < len(H) = {n} for the Hankel realisation")
        Hk = np.empty((q * p, cols * m))
        for a in range(q):
            for b in range(cols):
                Hk[a * p:(a + 1) * p, b * m:(b + 1) * m] = H[a + b + 1]
        Uh, sh, Vh = np.linalg.svd(Hk, full_matrices=False)
        if not sh[0] > 0:
            raise ValueError("Hankel matrix is zero: the Markov parameters carry no dynamics")
        order = n_states if n_states is not None else select_order(
            sh, min(max_order, sh.size - 1))
        if order > sh.size:
            raise ValueError(f"n_states = {order}: must be <= rank bound {sh.size} of the "
                             "Hankel matrix")
        r = np.sqrt(sh[:order])
        Ob = Uh[:, :order] * r
        Cb = (Vh[:order].T * r).T
        C = Ob[:p]
        B = Cb[:, :m]
        A = _shift_solve(Ob, p)
        sv = sh
    D = H[0]
    sysd = ct.ss(A, B, C, D, dt)
    return QMarkovResult(sys=sysd, singular_values=np.asarray(sv), order=int(order), q=q,
                         method=use, order_rule="n_states" if n_states is not None else "gap",
                         psd_defect=psd_defect, W=W, markov=H)


def identify(u, y, dt, n_markov=100, n_states=None, y_index=None, W=None, *, q=None,
             transient="zero", method="auto"):
    """Markov parameters by least squares, then the q-Markov COVER realisation.

    Parameters
    ----------
    u, y, n_markov, y_index, transient
        As :func:`markov_from_data` (multirate via y_index).  n_markov counts fast-rate
        parameters and must span the impulse response: Table 5's 100 cover 0.5 s at 5 ms,
        but the EVVT closed loop with K_P = 0.07 on plant (56) decays in about 4 s
        (slow pair s = -1.08 +- 1.30j), which needs about 900 (tests/test_qmarkov.py:
        100 give 5 dB errors in H; the paper's 100 are presumably at the 20-30 ms output
        rate, 2-3 s).
    dt : float
        Fast (input) sample period [s], e.g. 0.005.
    n_states : int, optional
        Model order (Table 5: 4); default :func:`select_order`.
    W : float or array_like (m, m), optional
        Input covariance for D_q; default the sample covariance of u (so R matches the
        output covariance of the data for a white input of that power).
    q, method
        As :func:`qmarkov_cover` (default q = n_markov // 2).

    Returns
    -------
    QMarkovResult
        With ``markov`` (the estimated H), ``residual_rms``, ``residual_ratio``,
        ``n_rows`` and ``regressor_condition`` filled in.
    """
    dt = _dt(dt)
    Phi, Y, _, U = _regression(u, y, n_markov, y_index, transient)
    theta, cond = _solve(Phi, Y, U, n_markov)
    H = _theta_to_H(theta, n_markov, U.shape[1])
    res = Y - Phi @ theta
    if W is None:
        W = np.atleast_2d(np.cov(U, rowvar=False))
        if not np.all(np.linalg.eigvalsh(W) > 0):
            raise ValueError("W: the sample covariance of u is singular; give W")
    fit = qmarkov_cover(H, n_states=n_states, W=W, q=q, dt=dt, method=method)
    ny = float(np.linalg.norm(Y))
    return replace(fit, residual_rms=np.sqrt(np.mean(res ** 2, axis=0)),
                   residual_ratio=float(np.linalg.norm(res) / ny) if ny > 0 else math.inf,
                   n_rows=int(Phi.shape[0]), regressor_condition=cond)


# -------------------------------------------------------------- model reduction
def _ss_mats(sys):
    A, B, C, D = (np.atleast_2d(np.asarray(M, dtype=float)) for M in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0] if A.size else 0
    if n == 0:
        A = np.zeros((0, 0))
        B = np.zeros((0, D.shape[1]))
        C = np.zeros((D.shape[0], 0))
    return A, B, C, D


def _controllable_part(A, B, C, tol):
    """Controllable part by the orthogonal staircase (Rosenbrock / Varga): B's range is
    the first block, then the range of the coupling of each new block into the rest,
    until that coupling is below ``tol`` times ||A|| (||B|| for the first block)."""
    n = A.shape[0]
    A, B, C = A.copy(), B.copy(), C.copy()
    thr = tol * np.linalg.norm(B, 2)
    nc, prev = 0, 0
    M = B
    while nc < n and M.size:
        U, sv, _ = np.linalg.svd(M, full_matrices=True)
        r = int(np.count_nonzero(sv > thr)) if sv.size else 0
        if r == 0:
            break
        T = np.eye(n)
        T[nc:, nc:] = U
        A, B, C = T.T @ A @ T, T.T @ B, C @ T
        prev, nc = nc, nc + r
        M = A[nc:, prev:nc]
        thr = tol * max(np.linalg.norm(A, 2), np.finfo(float).tiny)
    return A[:nc, :nc], B[:nc], C[:, :nc]


def _minreal(A, B, C, tol):
    """Minimal (controllable and observable) part, orthogonal staircase both ways."""
    if A.shape[0] == 0:
        return A, B, C
    A, B, C = _controllable_part(A, B, C, tol)
    At, Ct, Bt = _controllable_part(A.T, C.T, B.T, tol)
    return At.T, Bt.T, Ct.T


def _psd_factor(X):
    X = 0.5 * (X + X.T)
    s, U = np.linalg.eigh(X)
    return U * np.sqrt(np.clip(s, 0.0, None))


def _split_slow(A, B, C, stability_margin):
    """Block-diagonalise into the slow/unstable part (|z| >= 1 - margin) and the rest."""
    n = A.shape[0]
    if n == 0:
        return (A, B, C), (A, B, C)
    T, Z, k = sla.schur(A, output="real",
                        sort=lambda x, y: np.hypot(x, y) >= 1.0 - stability_margin)
    Bt, Ct = Z.T @ B, C @ Z
    if 0 < k < n:
        # x = S xi with S = [[I, X], [0, I]], T11 X - X T22 = -T12 (disjoint spectra)
        X = sla.solve_sylvester(T[:k, :k], -T[k:, k:], -T[:k, k:])
        Bt = np.vstack([Bt[:k] - X @ Bt[k:], Bt[k:]])
        Ct = np.hstack([Ct[:, :k], Ct[:, :k] @ X + Ct[:, k:]])
    return (T[:k, :k], Bt[:k], Ct[:, :k]), (T[k:, k:], Bt[k:], Ct[:, k:])


def balanced_truncation(sys, order=None, *, tol=1e-9, stability_margin=1e-3):
    """Balanced truncation of a discrete system, keeping its slow / unstable part exactly.

    1. The poles with |z| >= 1 - ``stability_margin`` (integrators at z = 1, unstable or
       nearly unstable modes, whose Gramians do not exist or are ill-conditioned) are
       split off by an ordered real Schur form and a Sylvester equation (block
       diagonalisation).
    2. Both parts are reduced to their minimal (controllable and observable) part by the
       orthogonal staircase with relative tolerance ``tol``: this removes exact pole/zero
       cancellations (Gramian-based tests cannot: the Gramians from
       ``scipy.linalg.solve_discrete_lyapunov`` resolve Hankel singular values only down
       to about sqrt(eps) ~ 1e-8 of the largest).
    3. The slow part is kept; the stable part is balanced (square-root method) and
       truncated to ``order`` minus the kept states.  D is unchanged.  The usual bound
       holds for the stable part: ||G - G_r||_inf <= 2 sum of the dropped Hankel singular
       values.

    Parameters
    ----------
    sys : control.StateSpace, discrete
    order : int, optional
        Total number of states wanted; default: the minimal realisation of step 2, not
        truncated (and not balanced).
    tol : float
        Relative rank tolerance of the staircase (step 2).
    stability_margin : float
        Poles with |z| >= 1 - stability_margin are kept, not truncated.

    Returns
    -------
    sysr : control.StateSpace
    hsv : ndarray
        Hankel singular values of the minimal stable part (descending).

    Raises
    ------
    ValueError
        ``order`` below the number of kept slow / unstable states, or above the minimal
        order (the message gives both numbers).
    """
    A, B, C, D = _ss_mats(sys)
    (Au, Bu, Cu), (As, Bs, Cs) = _split_slow(A, B, C, stability_margin)
    Au, Bu, Cu = _minreal(Au, Bu, Cu, tol)
    As, Bs, Cs = _minreal(As, Bs, Cs, tol)
    nu, ns = Au.shape[0], As.shape[0]
    if ns:
        Wc = sla.solve_discrete_lyapunov(As, Bs @ Bs.T)
        Wo = sla.solve_discrete_lyapunov(As.T, Cs.T @ Cs)
        Lc, Lo = _psd_factor(Wc), _psd_factor(Wo)
        Ub, hsv, Vbt = np.linalg.svd(Lo.T @ Lc)
    else:
        hsv = np.zeros(0)
    if order is None:
        r = ns
        Ar, Br, Cr = As, Bs, Cs
    else:
        order = _int_ge("order", order, 0)
        if order < nu:
            raise ValueError(f"order = {order}: must be >= {nu}, the number of kept slow/"
                             f"unstable states (|z| >= 1 - stability_margin = "
                             f"{1 - stability_margin:g})")
        if order > nu + ns or (order > nu and not hsv[order - nu - 1] > 0):
            raise ValueError(f"order = {order}: must be <= the minimal order {nu + ns} "
                             "of the system (the other states cancel)")
        r = order - nu
        sr = hsv[:r] ** -0.5
        Tr = Lc @ Vbt[:r].T * sr
        Tl = (Ub[:, :r] * sr).T @ Lo.T
        Ar, Br, Cr = Tl @ As @ Tr, Tl @ Bs, Cs @ Tr
    An = sla.block_diag(Au, Ar) if (nu + r) else np.zeros((0, 0))
    return ct.ss(An, np.vstack([Bu, Br]), np.hstack([Cu, Cr]), D, sys.dt), hsv


def _as_ss(K, dt):
    """Controller K as (A, B, C, D) matrices with the right dt."""
    if isinstance(K, (ct.StateSpace, ct.TransferFunction)):
        Ks = ct.ss(K) if isinstance(K, ct.TransferFunction) else K
        if Ks.nstates and Ks.dt not in (dt, True) and not (
                isinstance(Ks.dt, float) and math.isclose(Ks.dt, dt, rel_tol=1e-9)):
            raise ValueError(f"K.dt = {Ks.dt!r}: must equal the sample period of H, {dt!r}")
        return _ss_mats(Ks)
    Kd = np.atleast_2d(np.asarray(K, dtype=float))
    if not np.all(np.isfinite(Kd)):
        raise ValueError(f"K = {K!r}: must be finite")
    return np.zeros((0, 0)), np.zeros((0, Kd.shape[1])), np.zeros((Kd.shape[0], 0)), Kd


def indirect_closed_loop(H_sys, K, order=None, *, tol=1e-9, stability_margin=1e-3):
    """Plant from the identified closed loop, eq. (44): G = H (I - H)^-1 K^-1.

    With y = H r the closed loop of y = G u, u = K (r - y), eq. (43):
    H = G K (I + G K)^-1, so H (I - H)^-1 = G K and G = H (I - H)^-1 K^-1.  In state space
    H (I - H)^-1 is H under positive unit feedback, (A + B M C, B M, M C, M - I) with
    M = (I - D)^-1, of the order of H; K^-1 (biproper K) adds K's order, and its poles
    (K's zeros) and zeros (K's poles) cancel those of G K exactly in theory and nearly for
    an identified H.  The result goes through :func:`balanced_truncation`: poles with
    |z| >= 1 - ``stability_margin`` (the integrator of a phaser plant, which (I - H)^-1
    restores from the unit DC gain of H, or an unstable plant) are kept; exact
    cancellations are removed by the staircase (also at z = 1, e.g. a PI controller's
    pole against the zero of K^-1); near cancellations, as left by an identified H, are
    removed only when ``order`` is given, by balancing and truncating the stable part.
    For a static K no state is added and nothing cancels.

    Sensitivity: G inherits the relative error of H divided by |1 - H|, which is small
    where the loop gain is high (near DC, for an integrating plant) and large where |H|
    is small (above the closed-loop bandwidth), so noisy data give the largest relative
    errors of G at high frequency.

    Parameters
    ----------
    H_sys : control.StateSpace, discrete, p x p
        Identified closed loop r -> y.
    K : float, array_like (p, p), control.StateSpace or control.TransferFunction
        Controller of u = K (r - y): static gain (the paper: K_P = 0.07) or a biproper
        discrete system with the same dt.
    order : int, optional
        States of the returned plant (e.g. 4, the order of Table 5); default the minimal
        realisation (exact cancellations removed, see above).
    tol, stability_margin
        As :func:`balanced_truncation`.

    Returns
    -------
    control.StateSpace
        The plant G (u -> y), sample period of H_sys.
    """
    Ah, Bh, Ch, Dh = _ss_mats(H_sys)
    dt = H_sys.dt
    if dt is None or dt is False or (dt is not True and not dt > 0):
        raise ValueError(f"H_sys.dt = {dt!r}: must be a discrete-time system (dt > 0)")
    p = Dh.shape[0]
    if Dh.shape != (p, p):
        raise ValueError(f"H_sys: {p} outputs x {Dh.shape[1]} inputs: must be square "
                         "(reference and output of the same size)")
    Mi = np.eye(p) - Dh
    if np.linalg.cond(Mi) > 1e12:
        raise ValueError("H_sys: I - D is singular (closed loop with unit feedthrough); "
                         "(I - H)^-1 is improper")
    M = np.linalg.inv(Mi)
    Ap, Bp, Cp, Dp = Ah + Bh @ M @ Ch, Bh @ M, M @ Ch, M - np.eye(p)
    Ak, Bk, Ck, Dk = _as_ss(K, dt)
    if Dk.shape != (p, p):
        raise ValueError(f"K: {Dk.shape[0]} x {Dk.shape[1]}: must be square {p} x {p} to be "
                         "inverted (eq. (44))")
    if np.linalg.cond(Dk) > 1e12:
        raise ValueError(f"K: D = {Dk.tolist()} is singular: K^-1 is improper; eq. (44) "
                         "needs a static gain or a biproper K")
    Dki = np.linalg.inv(Dk)
    Aki, Bki, Cki = Ak - Bk @ Dki @ Ck, Bk @ Dki, -Dki @ Ck
    nk, npp = Aki.shape[0], Ap.shape[0]
    # series: u -> K^-1 -> v -> H(I-H)^-1 -> y
    A = np.block([[Aki, np.zeros((nk, npp))], [Bp @ Cki, Ap]])
    B = np.vstack([Bki, Bp @ Dki])
    C = np.hstack([Dp @ Cki, Cp])
    D = Dp @ Dki
    G = ct.ss(A, B, C, D, dt)
    return balanced_truncation(G, order, tol=tol, stability_margin=stability_margin)[0]
