# controllers.occ: output covariance constraint (OCC) control design by LQG iteration.
"""Output covariance constraint (OCC) synthesis, continuous or discrete time.

Problem (after Zhu, Rotea & Skelton, SIAM J. Control Optim. 35(1), 1997): for the plant

    x' = A x + B u + D wp        (x(k+1) = ... in discrete time)
    y  = Cy x                    performance outputs
    z  = M x + v                 measurements

with white process noise wp (intensity / covariance Wp > 0) and white measurement noise v
(V > 0), find the stabilising controller from z to u that minimises the control cost
J = trace(R U), U = E[u u'], subject to the output variance bounds
Y_ii = E[y_i^2] <= ybar_i, i = 1..ny.  In continuous time the covariances are the
stationary ones of the white-noise-driven loop (Wp, V are intensities).

The optimum is the LQG controller for an output weight Q = diag(q) (the q_i are the
Lagrange multipliers of the constraints).  :func:`occ_design` finds q by the dual-ascent
update q_i <- q_i (Y_ii / ybar_i)^n, solving the estimator Riccati equation once and one
regulator Riccati equation (``ct.care`` / ``ct.dare``) and one Lyapunov equation
(``ct.lyap`` / ``ct.dlyap``) per iteration; the plant's ``dt`` chooses continuous or
discrete time.

Sign convention
---------------
The LQG law is u = G xc with xc driven by +F z (see :class:`LQGDesign`).  The paper's
K(s) of eqs. (42) and (59) acts on the phase error e = r - z, u = K(s) e, so every
``controller_ss`` / ``controller_tf`` returned here maps the *error* e = r - z to u: for
regulation (r = 0, e = -z) it is minus the LQG transfer from z to u.
:attr:`LQGDesign.measurement_ss` is the LQG transfer from z to u itself.

Units are the plant's: Y in (output unit)^2, U in (input unit)^2, q in
J-units per (output unit)^2; in continuous time Wp and V are spectral intensities
((noise unit)^2 s) and Y, U are variances of the white-noise-driven loop.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
import warnings

import control as ct
import numpy as np

__all__ = ["LQGDesign", "ClosedLoopCovariance", "OCCResult", "OCCError", "lqg",
           "closed_loop_covariance", "occ_design", "DEFAULT_EXPONENT", "Q_MAX_FACTOR", "STATUSES"]

#: Default exponent n of the update q_i <- q_i (Y_ii / ybar_i)^n.  Near the fixed point
#: log q moves by a factor 1 + n s per iteration, s = d log Y / d log q (about -0.4 on
#: plant (40) at the (42) design), so n must satisfy n |s| < 2.  Iterations to tol = 1e-4
#: from the default q0, measured (n = 0.5 / 1 / 2 / 3 / 4; none = no convergence in 500):
#: plant (40), ybar 5.03: 40 / 18 / 6 / 8 / 26, n = 6, 8, 16 none; bench (56), ybar 306:
#: 46 / 22 / 9 / 4 / 10, n = 6, 8 none; (40) sampled at 5 ms: 41 / 18 / 4 / 16 / none;
#: double integrator with two outputs: 26 / 12 / 7 / 9 / none.  n = 1 is the safe default.
DEFAULT_EXPONENT = 1.0
#: Default q_max_i = Q_MAX_FACTOR * trace(R) / ybar_i: a weight at which the output term
#: outweighs the control term by ~1e8 in the problem's own scale; a constraint still
#: violated there is reported infeasible.
Q_MAX_FACTOR = 1e8
#: The values of :attr:`OCCResult.status`.
STATUSES = ("converged", "infeasible", "max_iter", "numerical")

_RANK_TOL = 1e-9          # relative singular-value tolerance of the PBH tests
_BOUNDARY_TOL = 1e-9      # relative distance of an eigenvalue to the stability boundary
_PROBE_EVERY = 10         # iterations between two infeasibility probes


class OCCError(RuntimeError):
    """Raised by :func:`occ_design` with ``raise_on_failure=True`` when it does not converge.

    Attributes
    ----------
    result : OCCResult
        The result that would have been returned (``status`` says why).
    """

    def __init__(self, message: str, result: "OCCResult"):
        super().__init__(message)
        self.result = result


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


@dataclasses.dataclass(frozen=True)
class OCCResult:
    """Result of :func:`occ_design`.

    Attributes
    ----------
    controller_ss : control.StateSpace
        The OCC controller from the error e = r - z to u (u = K e; for regulation e = -z).
    controller_tf : control.TransferFunction
        The same as a transfer function (matrix).
    q : numpy.ndarray
        Output weights (Lagrange multipliers) of the returned controller, q_i >= 0.
    Y : numpy.ndarray
        Achieved output variances Y_ii (the constrained quantities) [(output unit)^2].
    U : numpy.ndarray
        Achieved control covariance E[u u'] (m x m) [(input unit)^2].
    J : float
        Control cost trace(R U) (equals U for one input and R = 1).
    ybar : numpy.ndarray
        The output variance bounds.
    iterations : int
        Number of LQG designs evaluated by the iteration (not counting probes).
    converged : bool
        True if ``status == "converged"``.
    status : str
        "converged": every constraint holds within ``tol`` and is active
        (|Y_ii / ybar_i - 1| <= tol) or has a negligible multiplier
        (Y_ii <= ybar_i and q_i ybar_i <= tol J).  "infeasible": a constraint is still violated at
        q_i = q_max_i.  "max_iter": neither within ``max_iter`` iterations.
        "numerical": a Riccati or Lyapunov solution broke down during the iteration.
    message : str
        Human-readable explanation of the status.
    history : tuple of (numpy.ndarray, numpy.ndarray)
        (q, Y) of every iteration, in order.
    exponent : float
        The exponent n used.
    lqg : LQGDesign
        The LQG design of the returned q (None for the zero controller, see Notes of
        :func:`occ_design`).
    covariance : ClosedLoopCovariance
        The closed-loop covariances of the returned controller.
    """

    controller_ss: ct.StateSpace
    controller_tf: ct.TransferFunction
    q: np.ndarray
    Y: np.ndarray
    U: np.ndarray
    J: float
    ybar: np.ndarray
    iterations: int
    converged: bool
    status: str
    message: str
    history: tuple
    exponent: float
    lqg: LQGDesign | None
    covariance: ClosedLoopCovariance


# --- validation -----------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class _Problem:
    A: np.ndarray
    B: np.ndarray
    D: np.ndarray
    Cy: np.ndarray
    M: np.ndarray
    Wp: np.ndarray
    V: np.ndarray
    R: np.ndarray | None
    dt: float
    discrete: bool


def _fmt(value) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(value)
    return np.array2string(arr, precision=6, threshold=20, separator=", ").replace("\n", "")


def _real_matrix(name: str, value, shape=None) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a real matrix") from None
    if arr.ndim == 1:
        arr = arr[None, :] if shape is None or shape[0] in (1, None) else arr[:, None]
    if arr.ndim != 2:
        raise ValueError(f"{name} = {_fmt(value)}: must be a 2-D matrix")
    if shape is not None:
        for axis, size in enumerate(shape):
            if size is not None and arr.shape[axis] != size:
                raise ValueError(f"{name} has shape {arr.shape}: must be "
                                 f"{tuple('any' if s is None else s for s in shape)}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} = {_fmt(value)}: must be finite")
    return arr


def _weight(name: str, value, size: int, definite: bool = True) -> np.ndarray:
    """Scalar (times I), vector (diagonal) or symmetric matrix; positive (semi)definite."""
    rule = "> 0" if definite else ">= 0"
    kind = "positive definite" if definite else "positive semidefinite"
    if isinstance(value, bool):
        raise ValueError(f"{name} = {value!r}: must be a number or a matrix")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number, a vector or a matrix") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} = {_fmt(value)}: must be finite")
    if arr.ndim == 0:
        if not (arr > 0 if definite else arr >= 0):
            raise ValueError(f"{name} = {value!r}: must be {rule}")
        return float(arr) * np.eye(size)
    if arr.ndim == 1:
        if arr.size != size:
            raise ValueError(f"{name} has {arr.size} entries: must have {size} (one per channel)")
        if not np.all(arr > 0 if definite else arr >= 0):
            raise ValueError(f"{name} = {_fmt(value)}: every entry must be {rule}")
        return np.diag(arr)
    if arr.shape != (size, size):
        raise ValueError(f"{name} has shape {arr.shape}: must be ({size}, {size}) or a scalar")
    scale = max(1.0, float(np.max(np.abs(arr))))
    if np.max(np.abs(arr - arr.T)) > 1e-10 * scale:
        raise ValueError(f"{name} = {_fmt(value)}: must be symmetric")
    arr = 0.5 * (arr + arr.T)
    low = float(np.min(np.linalg.eigvalsh(arr)))
    if (low <= 0) if definite else (low < -1e-12 * scale):
        raise ValueError(f"{name} = {_fmt(value)}: must be {kind} (smallest eigenvalue {low:.3g})")
    return arr


def _as_ss(plant) -> ct.StateSpace:
    if isinstance(plant, ct.TransferFunction):
        plant = ct.ss(plant)
    if not isinstance(plant, ct.StateSpace):
        raise ValueError(f"plant = {plant!r}: must be a control.StateSpace or control.TransferFunction")
    if plant.nstates == 0:
        raise ValueError("plant.nstates = 0: the plant must have at least one state")
    return plant


def _problem(plant, Wp, V, R, D, Cy, M, need_R: bool = True) -> _Problem:
    plant = _as_ss(plant)
    A = _real_matrix("plant.A", plant.A)
    n = A.shape[0]
    B = _real_matrix("plant.B", plant.B, (n, None))
    C = _real_matrix("plant.C", plant.C, (None, n))
    if (Cy is None or M is None) and np.any(np.asarray(plant.D) != 0):
        raise ValueError(f"plant.D = {_fmt(plant.D)}: must be zero (strictly proper plant: no "
                         "feedthrough from u to the outputs)")
    Dn = B if D is None else _real_matrix("D", D, (n, None))
    Cy = C if Cy is None else _real_matrix("Cy", Cy, (None, n))
    M = C if M is None else _real_matrix("M", M, (None, n))
    m, nw, nz = B.shape[1], Dn.shape[1], M.shape[0]
    Wp = _weight("Wp", Wp, nw)
    V = _weight("V", V, nz)
    Rm = _weight("R", R, m) if (need_R or R is not None) else None
    discrete = bool(ct.isdtime(plant, strict=True))
    dt = plant.dt if discrete else 0
    prob = _Problem(A, B, Dn, Cy, M, Wp, V, Rm, dt, discrete)
    _check_structure(prob)
    return prob


def _modes(A: np.ndarray, E: np.ndarray, discrete: bool, where: str) -> list:
    """Eigenvalues of A in ``where`` ('unstable' or 'boundary') that fail the PBH rank test
    rank [A - lambda I, E] = n (E is B for controllability, C' with A' for observability)."""
    n = A.shape[0]
    scale = max(1.0, float(np.linalg.norm(A, 2)))
    bad = []
    for lam in np.linalg.eigvals(A):
        dist = abs(lam) - 1.0 if discrete else lam.real
        if where == "unstable" and dist < -_BOUNDARY_TOL * scale:
            continue
        if where == "boundary" and abs(dist) > _BOUNDARY_TOL * scale:
            continue
        pbh = np.hstack([A - lam * np.eye(n), E])
        sv = np.linalg.svd(pbh, compute_uv=False)
        if sv[-1] <= _RANK_TOL * max(scale, float(np.linalg.norm(E, 2))):
            bad.append(complex(lam))
    return bad


def _check_structure(p: _Problem) -> None:
    region = "outside or on the unit circle" if p.discrete else "in the closed right half-plane"
    boundary = "on the unit circle" if p.discrete else "on the imaginary axis"
    bad = _modes(p.A, p.B, p.discrete, "unstable")
    if bad:
        raise ValueError(f"plant.B: (A, B) is not stabilisable: mode(s) {_fmt(bad)} {region} "
                         "are uncontrollable from u")
    bad = _modes(p.A.T, p.M.T, p.discrete, "unstable")
    if bad:
        raise ValueError(f"M: (M, A) is not detectable: mode(s) {_fmt(bad)} {region} "
                         "are unobservable from the measurement z")
    bad = _modes(p.A, p.D, p.discrete, "boundary")
    if bad:
        raise ValueError(f"D: mode(s) {_fmt(bad)} {boundary} are not excited by the process "
                         "noise (D); the estimator Riccati equation has no stabilising solution")


def _check_ybar(ybar, ny: int) -> np.ndarray:
    if isinstance(ybar, numbers.Real) and not isinstance(ybar, bool):
        if ny != 1:
            raise ValueError(f"ybar = {ybar!r}: must have {ny} entries (one per performance output)")
        if not math.isfinite(ybar) or ybar <= 0:
            raise ValueError(f"ybar = {ybar!r}: must be a finite number > 0")
        return np.array([float(ybar)])
    try:
        arr = np.array(ybar, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"ybar = {ybar!r}: must be a number or a vector") from None
    if arr.size != ny:
        raise ValueError(f"ybar has {arr.size} entries: must have {ny} (one per performance output)")
    for i, value in enumerate(arr.tolist()):
        if not math.isfinite(value) or value <= 0:
            raise ValueError(f"ybar[{i}] = {value!r}: must be a finite number > 0")
    return arr


def _positive(name: str, value) -> float:
    if not isinstance(value, numbers.Real) or isinstance(value, bool) or not math.isfinite(value) \
            or value <= 0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return float(value)


def _vector(name: str, value, size: int, rule: str = "> 0") -> np.ndarray:
    try:
        arr = np.array(value, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number or a vector") from None
    if arr.size == 1 and size > 1:
        arr = np.full(size, arr[0])
    if arr.size != size:
        raise ValueError(f"{name} has {arr.size} entries: must have {size}")
    ok = (arr > 0) if rule == "> 0" else (arr >= 0)
    if not np.all(np.isfinite(arr) & ok):
        raise ValueError(f"{name} = {_fmt(arr)}: every entry must be finite and {rule}")
    return arr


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
        raise ValueError(f"{field}: the {what} Riccati equation has no stabilising solution "
                         f"({exc})") from None
    X = np.asarray(X, dtype=float)
    G = np.asarray(G, dtype=float)
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(G))):
        raise ValueError(f"{field}: the {what} Riccati solution is not finite")
    return 0.5 * (X + X.T), G


def _is_stable(poles: np.ndarray, discrete: bool) -> bool:
    return bool(np.all(np.abs(poles) < 1.0) if discrete else np.all(poles.real < 0))


def _margin(poles: np.ndarray, discrete: bool) -> str:
    return (f"max |pole| = {np.max(np.abs(poles)):.6g}" if discrete
            else f"max Re(pole) = {np.max(poles.real):.6g}")


def _estimator(p: _Problem):
    """Estimator Riccati solution S and gain F (they do not depend on Q)."""
    A, M, D = p.A, p.M, p.D
    W = D @ p.Wp @ D.T
    S, Ge = _solve_are(p, A.T, M.T, 0.5 * (W + W.T), p.V, "D", "estimator")
    F = Ge.T
    est = np.linalg.eigvals(A - F @ M)
    if not _is_stable(est, p.discrete):
        raise ValueError(f"D: the estimator Riccati solution does not stabilise A - F M "
                         f"({_margin(est, p.discrete)})")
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
        raise ValueError(f"Q = {shown}: the regulator Riccati solution does not stabilise A + B G "
                         f"({_margin(reg, p.discrete)}); (Cy' Q Cy, A) must have no unobservable "
                         "mode on the stability boundary")
    S, F = _estimator(p) if estimator is None else estimator
    Ac = A + B @ G - F @ M
    if p.discrete:
        cost = float(np.trace(Qx @ S) + np.trace(P @ F @ (M @ S @ M.T + p.V) @ F.T))
    else:
        cost = float(np.trace(Qx @ S) + np.trace(P @ F @ p.V @ F.T))
    nz, m = M.shape[0], B.shape[1]
    zero = np.zeros((m, nz))
    return LQGDesign(G=G, F=F, P=P, S=S, Q=Q, A_c=Ac,
                     controller_ss=ct.ss(Ac, -F, G, zero, p.dt),
                     measurement_ss=ct.ss(Ac, F, G, zero, p.dt),
                     lqg_cost=cost, dt=p.dt)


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


def closed_loop_covariance(plant, controller, Wp, V, D=None, Cy=None, M=None,
                           feedback: str = "error") -> ClosedLoopCovariance:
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
        raise ValueError(f"controller = {controller!r}: must be a control.StateSpace or "
                         "control.TransferFunction")
    m, nz = p.B.shape[1], p.M.shape[0]
    if controller.ninputs != nz or controller.noutputs != m:
        raise ValueError(f"controller has {controller.ninputs} inputs x {controller.noutputs} outputs: "
                         f"must have {nz} inputs (measurements) x {m} outputs (plant inputs)")
    c_discrete = bool(ct.isdtime(controller, strict=True))
    if c_discrete != p.discrete or (p.discrete and controller.dt is not True and p.dt is not True
                                    and not math.isclose(controller.dt, p.dt, rel_tol=1e-9)):
        raise ValueError(f"controller.dt = {controller.dt!r}: must match plant.dt = {p.dt!r}")
    sign = -1.0 if feedback == "error" else 1.0
    nc = controller.nstates
    Ac = np.asarray(controller.A, dtype=float).reshape(nc, nc)
    Bc = sign * np.asarray(controller.B, dtype=float).reshape(nc, nz)
    Cc = np.asarray(controller.C, dtype=float).reshape(m, nc)
    Dc = sign * np.asarray(controller.D, dtype=float).reshape(m, nz)
    if not p.discrete and np.any(Dc != 0):
        raise ValueError(f"controller.D = {_fmt(controller.D)}: must be zero in continuous time "
                         "(a feedthrough of white measurement noise has infinite variance)")
    return _covariance(p, Ac, Bc, Cc, Dc)


# --- OCC iteration ---------------------------------------------------------------------------

def _zero_controller(p: _Problem):
    m, nz = p.B.shape[1], p.M.shape[0]
    z = np.zeros
    return ct.ss(z((0, 0)), z((0, nz)), z((m, 0)), z((m, nz)), p.dt)


def _freeze(*arrays):
    for a in arrays:
        if isinstance(a, np.ndarray):
            a.setflags(write=False)


def _evaluate(p: _Problem, q: np.ndarray, estimator):
    des = _lqg(p, np.diag(q), estimator)
    cov = _covariance(p, des.A_c, des.F, des.G, np.zeros((p.B.shape[1], p.M.shape[0])))
    Y = np.diag(cov.Y).copy()
    J = float(np.trace(p.R @ cov.U))
    scale = max(1.0, float(np.max(np.abs(cov.X))))
    if np.min(np.linalg.eigvalsh(cov.X)) < -1e-8 * scale or np.any(Y < 0) or J < 0:
        raise ValueError(f"q = {_fmt(q)}: the closed-loop covariance is not positive semidefinite "
                         "(numerical breakdown)")
    return des, cov, Y, J


def occ_design(plant, ybar, Wp, V, R, D=None, Cy=None, M=None, q0=None,
               exponent: float = DEFAULT_EXPONENT, tol: float = 1e-4, max_iter: int = 500,
               q_max=None, raise_on_failure: bool = False) -> OCCResult:
    """Output covariance constraint design: min trace(R U) s.t. Y_ii <= ybar_i.

    Iterates LQG designs with output weight Q = diag(q), updating
    q_i <- min(q_i (Y_ii / ybar_i)^n, q_max_i) (dual ascent in log q, Zhu, Rotea &
    Skelton 1997) until the KKT conditions hold within ``tol`` (see
    :attr:`OCCResult.status`).

    Parameters
    ----------
    plant : control.StateSpace or control.TransferFunction
        (A, B, C, 0), strictly proper; continuous (dt = 0) or discrete time.
    ybar : float or sequence of float
        Output variance bounds, one per performance output, each > 0
        [(output unit)^2].
    Wp, V, R : float or array
        Process noise, measurement noise and control weights, each > 0 (see :func:`lqg`).
    D, Cy, M : array, optional
        Noise input (default B), performance outputs and measurements (default plant.C).
    q0 : float or sequence of float, optional
        Initial weights, each > 0.  Default trace(R) / ybar_i.
    exponent : float, optional
        n > 0 of the update.  See :data:`DEFAULT_EXPONENT` for measured behaviour.
    tol : float, optional
        Relative tolerance, 0 < tol < 1: on Y_ii / ybar_i for active constraints and on
        q_i ybar_i / J for inactive ones.
    max_iter : int, optional
        Maximum number of iterations, >= 1.
    q_max : float or sequence of float, optional
        Largest weight tried, > q0.  Default Q_MAX_FACTOR * trace(R) / ybar_i.  A
        constraint still violated at q_max is declared infeasible.
    raise_on_failure : bool, optional
        If True, raise :class:`OCCError` instead of returning a result whose status is
        not "converged".

    Returns
    -------
    OCCResult
        ``controller_ss`` / ``controller_tf`` map the error e = r - z to u.

    Raises
    ------
    ValueError
        Invalid inputs (the message names the field, the value and the rule), or a
        Riccati equation without a stabilising solution at q0.
    OCCError
        Only with ``raise_on_failure=True``, when the status is not "converged".

    Notes
    -----
    Infeasibility: Y_ii is non-increasing in q_i, bounded below by what the estimation
    error allows, so a ybar below that bound drives q to infinity.  The update is capped
    at q_max; a constraint still violated at q_max gives "infeasible".  Whenever a
    violated constraint's log-log slope d log Y_ii / d log q_i predicts that reaching
    ybar_i needs q_i > q_max (or Y_ii stopped falling), the design with q_i = q_max and
    the other weights scaled by 1e-8 is probed (at most every 10 iterations) and
    infeasibility declared if Y_ii > ybar_i there too.  With one output this is a
    certificate up to q_max (Y is non-increasing in q); with several it tests each
    bound nearly alone, so bounds that are feasible one by one but not jointly are only
    caught when a weight reaches q_max (or end as "max_iter").

    If the plant is open-loop stable and the zero controller already meets every
    bound, it is the optimum (J = 0): it is returned with q = 0 and ``lqg = None``.
    """
    p = _problem(plant, Wp, V, R, D, Cy, M)
    ny = p.Cy.shape[0]
    ybar = _check_ybar(ybar, ny)
    n_exp = _positive("exponent", exponent)
    tol = _positive("tol", tol)
    if tol >= 1:
        raise ValueError(f"tol = {tol!r}: must be < 1")
    if not isinstance(max_iter, numbers.Integral) or isinstance(max_iter, bool) or max_iter < 1:
        raise ValueError(f"max_iter = {max_iter!r}: must be an integer >= 1")
    trace_r = float(np.trace(p.R))
    q = trace_r / ybar if q0 is None else _vector("q0", q0, ny)
    q_max = Q_MAX_FACTOR * trace_r / ybar if q_max is None else _vector("q_max", q_max, ny)
    if np.any(q_max <= q):
        raise ValueError(f"q_max = {_fmt(q_max)}: every entry must be > q0 = {_fmt(q)}")
    q_floor = q_max * 1e-30

    def finish(status, message, des, cov, Y, J, q_out, iterations, history):
        ctrl = des.controller_ss if des is not None else _zero_controller(p)
        q_out = np.array(q_out, dtype=float)
        Y = np.array(Y, dtype=float)
        U = np.array(cov.U, dtype=float)
        _freeze(q_out, Y, U, ybar, *(a for pair in history for a in pair))
        result = OCCResult(controller_ss=ctrl, controller_tf=ct.tf(ctrl), q=q_out, Y=Y, U=U, J=float(J),
                           ybar=ybar, iterations=iterations, converged=status == "converged",
                           status=status, message=message, history=tuple(history), exponent=n_exp,
                           lqg=des, covariance=cov)
        if raise_on_failure and status != "converged":
            raise OCCError(message, result)
        return result

    # the zero controller, when the open loop is stable and already meets every bound
    if _is_stable(np.linalg.eigvals(p.A), p.discrete):
        nz = p.M.shape[0]
        cov0 = _covariance(p, np.zeros((0, 0)), np.zeros((0, nz)), np.zeros((p.B.shape[1], 0)),
                           np.zeros((p.B.shape[1], nz)))
        Y0 = np.diag(cov0.Y).copy()
        if np.all(Y0 <= ybar):
            return finish("converged", "open loop already meets every bound: the zero controller "
                          "is optimal (J = 0, q = 0)", None, cov0, Y0, 0.0, np.zeros(ny), 0,
                          [(np.zeros(ny), Y0)])

    history = []
    estimator = _estimator(p)
    des, cov, Y, J = _evaluate(p, q, estimator)     # errors at q0 are input errors: raise
    last_probe = -_PROBE_EVERY
    probed_ok = None
    for k in range(1, max_iter + 1):
        if k > 1:
            try:
                des_k, cov_k, Y_k, J_k = _evaluate(p, q, estimator)
            except ValueError as exc:
                return finish("numerical", f"iteration {k}: LQG design failed at q = {_fmt(q)} ({exc}); "
                              "returning the previous iterate", des, cov, Y, J, history[-1][0],
                              k - 1, history)
            des, cov, Y, J = des_k, cov_k, Y_k, J_k
        history.append((q.copy(), Y.copy()))
        ratio = Y / ybar
        active_ok = np.abs(ratio - 1.0) <= tol
        slack_ok = (ratio <= 1.0) & (q * ybar <= tol * J)
        if np.all(ratio <= 1.0 + tol) and np.all(active_ok | slack_ok):
            n_act = int(np.sum(active_ok))
            return finish("converged", f"converged in {k} iterations: {n_act} of {ny} constraint(s) "
                          f"active, max Y/ybar = {np.max(ratio):.6f}", des, cov, Y, J, q, k, history)
        violated = ratio > 1.0 + tol
        at_cap = violated & (q >= q_max * (1 - 1e-12))
        if np.any(at_cap):
            i = int(np.flatnonzero(at_cap)[0])
            return finish("infeasible", _infeasible_message(i, ny, ybar, Y, q_max), des, cov, Y, J,
                          q, k, history)
        # early detection: extrapolate log Y_i against log q_i from the last two iterates
        if k >= 2 and np.any(violated) and k - last_probe >= _PROBE_EVERY:
            q_prev, Y_prev = history[-2]
            suspicious = []
            for i in np.flatnonzero(violated):
                dlq = math.log(q[i]) - math.log(q_prev[i])
                if dlq <= 0:
                    continue
                slope = (math.log(Y[i]) - math.log(Y_prev[i])) / dlq
                needed = math.inf if slope >= -1e-12 else math.log(q[i]) + math.log(ybar[i] / Y[i]) / slope
                if needed > math.log(q_max[i]):
                    suspicious.append(int(i))
            for i in suspicious:
                last_probe = k
                q_probe = q * 1e-8          # output i (nearly) alone, at its largest weight
                q_probe[i] = q_max[i]
                try:
                    _, _, Y_probe, _ = _evaluate(p, q_probe, estimator)
                except ValueError:
                    continue                # e.g. y_i alone does not detect a marginal mode
                if Y_probe[i] > ybar[i] * (1.0 + tol):
                    return finish("infeasible", _infeasible_message(i, ny, ybar, Y_probe, q_max)
                                  + f" (probe at iteration {k}, other weights x 1e-8)",
                                  des, cov, Y, J, q, k, history)
                probed_ok = k
        q = np.clip(q * ratio ** n_exp, q_floor, q_max)
    extra = "" if probed_ok is None else f"; the probe at iteration {probed_ok} found the bounds reachable"
    return finish("max_iter", f"not converged in {max_iter} iterations: max Y/ybar = "
                  f"{np.max(Y / ybar):.6f}, q = {_fmt(history[-1][0])}{extra}", des, cov, Y, J,
                  history[-1][0], max_iter, history)


def _infeasible_message(i: int, ny: int, ybar, Y, q_max) -> str:
    label = "ybar" if ny == 1 else f"ybar[{i}]"
    return (f"{label} = {ybar[i]:.6g}: infeasible: Y[{i}] = {Y[i]:.6g} > ybar at q[{i}] = q_max = "
            f"{q_max[i]:.3g} (the smallest variance reachable is above the bound, or needs q > q_max)")
