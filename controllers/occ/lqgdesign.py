# controllers.occ.lqgdesign: the LQG controller for an output weight and the closed-loop covariances.
"""LQG design for a given output weight, and stationary closed-loop covariances (Sec. 3.1).

The plant, continuous or discrete time by its ``dt``:

    x' = A x + B u + D wp        (x(k+1) = ... in discrete time)
    y  = Cy x                    performance outputs
    z  = M x + v                 measurements

with white process noise wp (intensity / covariance Wp > 0) and white measurement noise v
(V > 0).  :func:`lqg` returns the LQG controller minimising E[y'Q y + u'R u] (one
regulator and one estimator Riccati equation, ``ct.care`` / ``ct.dare``);
:func:`closed_loop_covariance` the stationary covariances Y = E[y y'] and U = E[u u'] of
the plant in a loop with any controller (one Lyapunov equation, ``ct.lyap`` /
``ct.dlyap``).  :func:`controllers.occ.occ_design` iterates the two.

Sign convention
---------------
The LQG law is u = G xc with xc driven by +F z (see :class:`LQGDesign`).  The paper's
K(s) of eqs. (42) and (59) acts on the phase error e = r - z, u = K(s) e, so every
``controller_ss`` / ``controller_tf`` returned here maps the *error* e = r - z to u: for
regulation (r = 0, e = -z) it is minus the LQG transfer from z to u.
:attr:`LQGDesign.measurement_ss` is the LQG transfer from z to u itself.

Units are the plant's: Y in (output unit)^2, U in (input unit)^2, Q in
J-units per (output unit)^2; in continuous time Wp and V are spectral intensities
((noise unit)^2 s) and Y, U are variances of the white-noise-driven loop.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import control as ct
import numpy as np

from ._problem import _fmt, _Problem, _problem, _weight

__all__ = ["LQGDesign", "ClosedLoopCovariance", "lqg", "closed_loop_covariance"]


@dataclasses.dataclass(frozen=True)
class LQGDesign:
    """An LQG controller and the Riccati solutions behind it.

    Attributes
    ----------
    G : numpy.ndarray
        Regulator gain (m x n), u = G xc.
    F : numpy.ndarray
        Estimator gain (n x nz).  Continuous time: Kalman-Bucy gain S M' V^-1.  Discrete
        time: the one-step *predictor* gain A S M' (M S M' + V)^-1 (xc = x(k|k-1)), so
        u(k) uses z up to k - 1.
    P : numpy.ndarray
        Stabilising solution of the regulator Riccati equation (state weight Cy' Q Cy,
        control weight R).
    S : numpy.ndarray
        Stabilising solution of the estimator Riccati equation (D Wp D', V); the
        steady-state estimation error covariance.
    Q : numpy.ndarray
        Output weight used (ny x ny).
    A_c : numpy.ndarray
        Controller state matrix A + B G - F M.
    controller_ss : control.StateSpace
        (A_c, -F, G, 0): from the error e = r - z to u (the paper's convention, see the
        module docstring).
    measurement_ss : control.StateSpace
        (A_c, F, G, 0): from the measurement z to u.
    lqg_cost : float
        The optimal LQG cost E[y'Q y + u'R u] from the Riccati solutions:
        trace(Cy'Q Cy S) + trace(P F V F') (continuous), trace(Cy'Q Cy S) +
        trace(P F (M S M' + V) F') (discrete).
    dt : float or bool
        The plant's sample time (0 for continuous time).
    """

    G: np.ndarray
    F: np.ndarray
    P: np.ndarray
    S: np.ndarray
    Q: np.ndarray
    A_c: np.ndarray
    controller_ss: ct.StateSpace
    measurement_ss: ct.StateSpace
    lqg_cost: float
    dt: float


@dataclasses.dataclass(frozen=True)
class ClosedLoopCovariance:
    """Stationary covariances of the plant-controller loop driven by wp and v.

    Attributes
    ----------
    X : numpy.ndarray
        Closed-loop state covariance ((n + nc) x (n + nc)), plant states first.
    Y : numpy.ndarray
        Performance output covariance Cy X11 Cy' (ny x ny).
    U : numpy.ndarray
        Control covariance E[u u'] (m x m).
    A_cl : numpy.ndarray
        Closed-loop state matrix.
    poles : numpy.ndarray
        Its eigenvalues.
    """

    X: np.ndarray
    Y: np.ndarray
    U: np.ndarray
    A_cl: np.ndarray
    poles: np.ndarray


# --- LQG and covariance ------------------------------------------------------------------


def _solve_are(p: _Problem, A, B, Q, R, field: str, what: str):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if p.discrete:
                X, _, G = ct.dare(A, B, Q, R, method="scipy")
            else:
                X, _, G = ct.care(A, B, Q, R, method="scipy")
    except (np.linalg.LinAlgError, ValueError, ArithmeticError, ct.ControlArgument) as exc:
        raise ValueError(
            f"{field}: the {what} Riccati equation has no stabilising solution ({exc})"
        ) from None
    X = np.asarray(X, dtype=float)
    G = np.asarray(G, dtype=float)
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(G))):
        raise ValueError(f"{field}: the {what} Riccati solution is not finite")
    return 0.5 * (X + X.T), G


def _is_stable(poles: np.ndarray, discrete: bool) -> bool:
    return bool(np.all(np.abs(poles) < 1.0) if discrete else np.all(poles.real < 0))


def _margin(poles: np.ndarray, discrete: bool) -> str:
    return (
        f"max |pole| = {np.max(np.abs(poles)):.6g}"
        if discrete
        else f"max Re(pole) = {np.max(poles.real):.6g}"
    )


def _estimator(p: _Problem):
    """Estimator Riccati solution S and gain F (they do not depend on Q)."""
    A, M, D = p.A, p.M, p.D
    W = D @ p.Wp @ D.T
    S, Ge = _solve_are(p, A.T, M.T, 0.5 * (W + W.T), p.V, "D", "estimator")
    F = Ge.T
    est = np.linalg.eigvals(A - F @ M)
    if not _is_stable(est, p.discrete):
        raise ValueError(
            f"D: the estimator Riccati solution does not stabilise A - F M "
            f"({_margin(est, p.discrete)})"
        )
    return S, F


def _lqg(p: _Problem, Q: np.ndarray, estimator=None) -> LQGDesign:
    A, B, M = p.A, p.B, p.M
    Qx = p.Cy.T @ Q @ p.Cy
    Qx = 0.5 * (Qx + Qx.T)
    P, Gp = _solve_are(p, A, B, Qx, p.R, "Q", "regulator")
    G = -Gp
    reg = np.linalg.eigvals(A + B @ G)
    if not _is_stable(reg, p.discrete):
        shown = _fmt(np.diag(Q)) if np.allclose(Q, np.diag(np.diag(Q))) else _fmt(Q)
        raise ValueError(
            f"Q = {shown}: the regulator Riccati solution does not stabilise A + B G "
            f"({_margin(reg, p.discrete)}); (Cy' Q Cy, A) must have no unobservable "
            "mode on the stability boundary"
        )
    S, F = _estimator(p) if estimator is None else estimator
    Ac = A + B @ G - F @ M
    if p.discrete:
        cost = float(np.trace(Qx @ S) + np.trace(P @ F @ (M @ S @ M.T + p.V) @ F.T))
    else:
        cost = float(np.trace(Qx @ S) + np.trace(P @ F @ p.V @ F.T))
    nz, m = M.shape[0], B.shape[1]
    zero = np.zeros((m, nz))
    return LQGDesign(
        G=G,
        F=F,
        P=P,
        S=S,
        Q=Q,
        A_c=Ac,
        controller_ss=ct.ss(Ac, -F, G, zero, p.dt),
        measurement_ss=ct.ss(Ac, F, G, zero, p.dt),
        lqg_cost=cost,
        dt=p.dt,
    )


def _covariance(p: _Problem, Ac, Bc, Cc, Dc) -> ClosedLoopCovariance:
    """Closed loop of the plant with u = Cc xc + Dc z, xc' = Ac xc + Bc z (z-convention)."""
    A, B, M, D = p.A, p.B, p.M, p.D
    nc = Ac.shape[0]
    nw, nz = D.shape[1], M.shape[0]
    Acl = np.block([[A + B @ Dc @ M, B @ Cc], [Bc @ M, Ac]])
    Dcl = np.block([[D, B @ Dc], [np.zeros((nc, nw)), Bc]])
    W = np.block([[p.Wp, np.zeros((nw, nz))], [np.zeros((nz, nw)), p.V]])
    poles = np.linalg.eigvals(Acl)
    if not _is_stable(poles, p.discrete):
        raise ValueError(f"controller: the closed loop is unstable ({_margin(poles, p.discrete)})")
    Qn = Dcl @ W @ Dcl.T
    Qn = 0.5 * (Qn + Qn.T)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        X = ct.dlyap(Acl, Qn, method="scipy") if p.discrete else ct.lyap(Acl, Qn, method="scipy")
    X = 0.5 * (np.asarray(X, dtype=float) + np.asarray(X, dtype=float).T)
    Cyb = np.hstack([p.Cy, np.zeros((p.Cy.shape[0], nc))])
    Cub = np.hstack([Dc @ M, Cc])
    Y = Cyb @ X @ Cyb.T
    U = Cub @ X @ Cub.T + (Dc @ p.V @ Dc.T if p.discrete else 0.0)
    return ClosedLoopCovariance(X=X, Y=0.5 * (Y + Y.T), U=0.5 * (U + U.T), A_cl=Acl, poles=poles)


def lqg(plant, Q, R, Wp, V, D=None, Cy=None, M=None) -> LQGDesign:
    """LQG controller for the output weight ``Q`` (continuous or discrete by ``plant.dt``).

    Minimises E[y'Q y + u'R u] (y = Cy x) for the plant of the module docstring:
    regulator Riccati equation with state weight Cy' Q Cy and control weight R (gain G,
    u = G xc), estimator Riccati equation with process noise D Wp D' and measurement
    noise V (gain F); controller xc' = (A + B G - F M) xc + F z.  Discrete time uses the
    one-step predictor (u(k) from z up to k - 1).

    Parameters
    ----------
    plant : control.StateSpace or control.TransferFunction
        (A, B, C, 0); strictly proper.  ``dt = 0``: continuous time, else discrete.
    Q : float, sequence or array
        Output weight (ny x ny) symmetric >= 0; a vector is diag(Q), a scalar Q I.
    R : float or array
        Control weight (m x m) symmetric > 0.
    Wp : float or array
        Process noise intensity (continuous) or covariance (discrete), (nw x nw) > 0.
    V : float or array
        Measurement noise intensity / covariance (nz x nz) > 0.
    D : array, optional
        Process noise input matrix (n x nw).  Default B (noise at the plant input).
    Cy : array, optional
        Performance outputs (ny x n).  Default plant.C.
    M : array, optional
        Measured outputs (nz x n).  Default plant.C.

    Returns
    -------
    LQGDesign
        Gains, Riccati solutions and the controller (``controller_ss`` acts on the error
        e = r - z, ``measurement_ss`` on z).

    Raises
    ------
    ValueError
        Bad shapes or weights, (A, B) not stabilisable, (M, A) not detectable, or a
        Riccati equation without a stabilising solution; the message names the field.
    """
    p = _problem(plant, Wp, V, R, D, Cy, M)
    return _lqg(p, _weight("Q", Q, p.Cy.shape[0], definite=False))


def closed_loop_covariance(
    plant, controller, Wp, V, D=None, Cy=None, M=None, feedback: str = "error"
) -> ClosedLoopCovariance:
    """Stationary covariances of the plant in a loop with ``controller``.

    Parameters
    ----------
    plant : control.StateSpace or control.TransferFunction
        As for :func:`lqg`.
    controller : control.StateSpace or control.TransferFunction
        nz inputs, m outputs, the plant's time base (same ``dt``).  In continuous
        time it must be strictly proper (white measurement noise through a feedthrough
        would give an infinite control covariance).
    Wp, V, D, Cy, M
        As for :func:`lqg`.
    feedback : {"error", "measurement"}
        "error" (default): u = K e with e = r - z = -z for regulation (the paper's and
        :attr:`OCCResult.controller_ss`'s convention); "measurement": u = K z.

    Returns
    -------
    ClosedLoopCovariance

    Raises
    ------
    ValueError
        Bad inputs, a time-base mismatch, a feedthrough in continuous time, or an
        unstable closed loop.
    """
    if feedback not in ("error", "measurement"):
        raise ValueError(f"feedback = {feedback!r}: must be 'error' or 'measurement'")
    p = _problem(plant, Wp, V, None, D, Cy, M, need_R=False)
    if isinstance(controller, ct.TransferFunction):
        controller = ct.ss(controller)
    if not isinstance(controller, ct.StateSpace):
        raise ValueError(
            f"controller = {controller!r}: must be a control.StateSpace or control.TransferFunction"
        )
    m, nz = p.B.shape[1], p.M.shape[0]
    if controller.ninputs != nz or controller.noutputs != m:
        raise ValueError(
            f"controller has {controller.ninputs} inputs x {controller.noutputs} outputs: "
            f"must have {nz} inputs (measurements) x {m} outputs (plant inputs)"
        )
    c_discrete = bool(ct.isdtime(controller, strict=True))
    if c_discrete != p.discrete or (
        p.discrete
        and controller.dt is not True
        and p.dt is not True
        and not math.isclose(controller.dt, p.dt, rel_tol=1e-9)
    ):
        raise ValueError(f"controller.dt = {controller.dt!r}: must match plant.dt = {p.dt!r}")
    sign = -1.0 if feedback == "error" else 1.0
    nc = controller.nstates
    Ac = np.asarray(controller.A, dtype=float).reshape(nc, nc)
    Bc = sign * np.asarray(controller.B, dtype=float).reshape(nc, nz)
    Cc = np.asarray(controller.C, dtype=float).reshape(m, nc)
    Dc = sign * np.asarray(controller.D, dtype=float).reshape(m, nz)
    if not p.discrete and np.any(Dc != 0):
        raise ValueError(
            f"controller.D = {_fmt(controller.D)}: must be zero in continuous time "
            "(a feedthrough of white measurement noise has infinite variance)"
        )
    return _covariance(p, Ac, Bc, Cc, Dc)
