# evvt_mj.ident.reduction: balanced truncation and the indirect closed-loop identification, eqs. (43)-(44).
"""The plant from the identified closed loop, eqs. (43)-(44), and its reduction (Sec. 6).

* :func:`indirect_closed_loop` - eq. (44): the plant G = H (I - H)^-1 K^-1 from the
  identified closed loop H (r -> y, u = K (r - y), eq. (43); H e.g. from
  :func:`evvt_mj.ident.cover.identify`), then reduced by
* :func:`balanced_truncation` (written here: ``control.balred``/``minreal``/``gram`` need
  slycot, which this project does not require), which keeps the slow / unstable part
  exactly and removes exact cancellations by an orthogonal staircase.

All discrete time; systems are ``control.StateSpace``.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
import scipy.linalg as sla

from ._checks import _int_ge, _ss_mats

__all__ = ["balanced_truncation", "indirect_closed_loop"]


# -------------------------------------------------------------- model reduction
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
    T, Z, k = sla.schur(
        A, output="real", sort=lambda x, y: np.hypot(x, y) >= 1.0 - stability_margin
    )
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
            raise ValueError(
                f"order = {order}: must be >= {nu}, the number of kept slow/"
                f"unstable states (|z| >= 1 - stability_margin = "
                f"{1 - stability_margin:g})"
            )
        if order > nu + ns or (order > nu and not hsv[order - nu - 1] > 0):
            raise ValueError(
                f"order = {order}: must be <= the minimal order {nu + ns} "
                "of the system (the other states cancel)"
            )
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
        if (
            Ks.nstates
            and Ks.dt not in (dt, True)
            and not (isinstance(Ks.dt, float) and math.isclose(Ks.dt, dt, rel_tol=1e-9))
        ):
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
        raise ValueError(
            f"H_sys: {p} outputs x {Dh.shape[1]} inputs: must be square "
            "(reference and output of the same size)"
        )
    Mi = np.eye(p) - Dh
    if np.linalg.cond(Mi) > 1e12:
        raise ValueError(
            "H_sys: I - D is singular (closed loop with unit feedthrough); (I - H)^-1 is improper"
        )
    M = np.linalg.inv(Mi)
    Ap, Bp, Cp, Dp = Ah + Bh @ M @ Ch, Bh @ M, M @ Ch, M - np.eye(p)
    Ak, Bk, Ck, Dk = _as_ss(K, dt)
    if Dk.shape != (p, p):
        raise ValueError(
            f"K: {Dk.shape[0]} x {Dk.shape[1]}: must be square {p} x {p} to be inverted (eq. (44))"
        )
    if np.linalg.cond(Dk) > 1e12:
        raise ValueError(
            f"K: D = {Dk.tolist()} is singular: K^-1 is improper; eq. (44) "
            "needs a static gain or a biproper K"
        )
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
