# evvt_mj.ident.cover: q-Markov COVER realisation, eqs. (53)-(54), and identify() (Table 5).
"""Identification of discrete-time linear models by q-Markov COVER (Sec. 6, Table 5).

Step 3 of the identification, after the Markov and covariance parameters of
:mod:`evvt_mj.ident.markov`:

* :func:`qmarkov_cover` - a state-space model that matches the first q Markov and
  covariance parameters (the q-Markov COVER of Williamson & Skelton 1989, Liu & Skelton
  1993), eqs. (53)-(54): D_q = R_q - H_q (I_q kron W) H_q' (= O_q X O_q', rank n),
  factor, read C, A, B, D; the order by :func:`select_order` unless given;
* :func:`identify` - :func:`~evvt_mj.ident.markov.markov_from_data` and
  :func:`qmarkov_cover` in one call; both return a :class:`QMarkovResult`.

The plant from an identified closed loop, eq. (44), is :mod:`evvt_mj.ident.reduction`.

**Q-identifiability and least squares.**  When R is computed from the (estimated) Markov
parameters, as :func:`identify` does, D_q equals the Gram matrix of the block Hankel matrix
of H1, H2, ... (weighted by I kron W) and is positive semidefinite by construction; with noisy H it has full rank
and the order is chosen from its eigenvalues (:func:`select_order`).  A and B are then the
least-squares fits of the shift and Markov equations (pseudo-inverses): the paper's "least
squares when not q-identifiable".  Covariance parameters measured from output data
(``R=`` argument, e.g. :func:`~evvt_mj.ident.markov.output_covariance`) can make D_q indefinite: its symmetric
part is factored, and if the retained eigenvalues do not dominate the negative ones the
realisation falls back to the Hankel (Ho-Kalman / ERA) realisation from the Markov
parameters alone; :attr:`QMarkovResult.method` says which was used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import control as ct
import numpy as np

from ._checks import _dt, _int_ge, _markov_array, _weight
from .markov import _regression, _solve, _theta_to_H, covariance_parameters

__all__ = ["QMarkovResult", "select_order", "qmarkov_cover", "identify", "SV_FLOOR"]

#: Relative floor of the singular values used by :func:`select_order` (below it = zero).
SV_FLOOR = 1e-14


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
        raise ValueError(
            "singular_values: the largest is not > 0: the Markov parameters "
            "carry no dynamics (all zero?)"
        )
    kmax = s.size - 1 if max_order is None else min(_int_ge("max_order", max_order, 1), s.size - 1)
    s = np.maximum(s, floor * s[0])
    gaps = np.log(s[:kmax] / s[1 : kmax + 1])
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
    low = blocks[np.abs(d)]  # (q, q, r, c)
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
            raise ValueError(
                f"n_states = {n_states}: must be <= (q - 1) * p = {max_order} (q = {q}); raise q"
            )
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
            raise ValueError(
                "D_q has no positive eigenvalue: the parameters carry no "
                "dynamics (all-zero H, or R inconsistent with H)"
            )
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
                Hk[a * p : (a + 1) * p, b * m : (b + 1) * m] = H[a + b + 1]
        Uh, sh, Vh = np.linalg.svd(Hk, full_matrices=False)
        if not sh[0] > 0:
            raise ValueError("Hankel matrix is zero: the Markov parameters carry no dynamics")
        order = n_states if n_states is not None else select_order(sh, min(max_order, sh.size - 1))
        if order > sh.size:
            raise ValueError(
                f"n_states = {order}: must be <= rank bound {sh.size} of the Hankel matrix"
            )
        r = np.sqrt(sh[:order])
        Ob = Uh[:, :order] * r
        Cb = (Vh[:order].T * r).T
        C = Ob[:p]
        B = Cb[:, :m]
        A = _shift_solve(Ob, p)
        sv = sh
    D = H[0]
    sysd = ct.ss(A, B, C, D, dt)
    return QMarkovResult(
        sys=sysd,
        singular_values=np.asarray(sv),
        order=int(order),
        q=q,
        method=use,
        order_rule="n_states" if n_states is not None else "gap",
        psd_defect=psd_defect,
        W=W,
        markov=H,
    )


def identify(
    u,
    y,
    dt,
    n_markov=100,
    n_states=None,
    y_index=None,
    W=None,
    *,
    q=None,
    transient="zero",
    method="auto",
):
    """Markov parameters by least squares, then the q-Markov COVER realisation.

    Parameters
    ----------
    u, y, n_markov, y_index, transient
        As :func:`markov_from_data` (multirate via y_index).  n_markov counts fast-rate
        parameters and must span the impulse response: Table 5's 100 cover 0.5 s at 5 ms,
        but the EVVT closed loop with K_P = 0.07 on plant (56) decays in about 4 s
        (slow pair s = -1.08 +- 1.30j), which needs about 900 (tests/test_qmarkov.py:
        100 leave more than 3 dB of error in H; the paper's 100 are presumably at the
        20-30 ms output rate, 2-3 s).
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
    return replace(
        fit,
        residual_rms=np.sqrt(np.mean(res**2, axis=0)),
        residual_ratio=float(np.linalg.norm(res) / ny) if ny > 0 else math.inf,
        n_rows=int(Phi.shape[0]),
        regressor_condition=cond,
    )
