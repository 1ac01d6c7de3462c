# controllers.occ.design: the OCC iteration (occ_design) and its result.
"""Output covariance constraint (OCC) design by LQG iteration (Sec. 3.1, eqs. (42), (59)).

Problem (after Zhu, Rotea & Skelton, SIAM J. Control Optim. 35(1), 1997): for the plant
of :mod:`controllers.occ.lqgdesign`, find the stabilising controller from z to u that
minimises the control cost J = trace(R U), U = E[u u'], subject to the output variance
bounds Y_ii = E[y_i^2] <= ybar_i, i = 1..ny.  In continuous time the covariances are the
stationary ones of the white-noise-driven loop (Wp, V are intensities).

The optimum is the LQG controller for an output weight Q = diag(q) (the q_i are the
Lagrange multipliers of the constraints).  :func:`occ_design` finds q by the dual-ascent
update q_i <- q_i (Y_ii / ybar_i)^n, solving the estimator Riccati equation once and one
regulator Riccati equation and one Lyapunov equation per iteration; the plant's ``dt``
chooses continuous or discrete time.  The returned controller maps the error e = r - z
to u (the paper's convention, see :mod:`controllers.occ.lqgdesign`).
"""

from __future__ import annotations

import dataclasses
import math
import numbers

import control as ct
import numpy as np

from ._problem import _check_ybar, _fmt, _positive, _Problem, _problem, _vector
from .lqgdesign import ClosedLoopCovariance, LQGDesign, _covariance, _estimator, _is_stable, _lqg

__all__ = ["OCCResult", "OCCError", "occ_design", "DEFAULT_EXPONENT", "Q_MAX_FACTOR", "STATUSES"]

#: Default exponent n of the update q_i <- q_i (Y_ii / ybar_i)^n.  Near the fixed point
#: log q moves by a factor 1 + n s per iteration, s = d log Y / d log q (about -0.4 on
#: plant (40) at the (42) design), so n must satisfy n |s| < 2: a larger n takes fewer
#: iterations until it nears that limit, and past it the update does not converge.  The
#: slope differs between problems (plant (40), the bench's (56), (40) sampled, several
#: outputs), so n = 1 is the safe default (:attr:`OCCResult.iterations` counts a
#: design's iterations).
DEFAULT_EXPONENT = 1.0
#: Default q_max_i = Q_MAX_FACTOR * trace(R) / ybar_i: a weight at which the output term
#: outweighs the control term by ~1e8 in the problem's own scale; a constraint still
#: violated there is reported infeasible.
Q_MAX_FACTOR = 1e8
#: The values of :attr:`OCCResult.status`.
STATUSES = ("converged", "infeasible", "max_iter", "numerical")

_PROBE_EVERY = 10  # iterations between two infeasibility probes


class OCCError(RuntimeError):
    """Raised by :func:`occ_design` with ``raise_on_failure=True`` when it does not converge.

    Attributes
    ----------
    result : OCCResult
        The result that would have been returned (``status`` says why).
    """

    def __init__(self, message: str, result: OCCResult):
        super().__init__(message)
        self.result = result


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
        raise ValueError(
            f"q = {_fmt(q)}: the closed-loop covariance is not positive semidefinite "
            "(numerical breakdown)"
        )
    return des, cov, Y, J


def occ_design(
    plant,
    ybar,
    Wp,
    V,
    R,
    D=None,
    Cy=None,
    M=None,
    q0=None,
    exponent: float = DEFAULT_EXPONENT,
    tol: float = 1e-4,
    max_iter: int = 500,
    q_max=None,
    raise_on_failure: bool = False,
) -> OCCResult:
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
        n > 0 of the update.  See :data:`DEFAULT_EXPONENT` for its convergence.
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
        result = OCCResult(
            controller_ss=ctrl,
            controller_tf=ct.tf(ctrl),
            q=q_out,
            Y=Y,
            U=U,
            J=float(J),
            ybar=ybar,
            iterations=iterations,
            converged=status == "converged",
            status=status,
            message=message,
            history=tuple(history),
            exponent=n_exp,
            lqg=des,
            covariance=cov,
        )
        if raise_on_failure and status != "converged":
            raise OCCError(message, result)
        return result

    # the zero controller, when the open loop is stable and already meets every bound
    if _is_stable(np.linalg.eigvals(p.A), p.discrete):
        nz = p.M.shape[0]
        cov0 = _covariance(
            p,
            np.zeros((0, 0)),
            np.zeros((0, nz)),
            np.zeros((p.B.shape[1], 0)),
            np.zeros((p.B.shape[1], nz)),
        )
        Y0 = np.diag(cov0.Y).copy()
        if np.all(Y0 <= ybar):
            return finish(
                "converged",
                "open loop already meets every bound: the zero controller "
                "is optimal (J = 0, q = 0)",
                None,
                cov0,
                Y0,
                0.0,
                np.zeros(ny),
                0,
                [(np.zeros(ny), Y0)],
            )

    history = []
    estimator = _estimator(p)
    des, cov, Y, J = _evaluate(p, q, estimator)  # errors at q0 are input errors: raise
    last_probe = -_PROBE_EVERY
    probed_ok = None
    for k in range(1, max_iter + 1):
        if k > 1:
            try:
                des_k, cov_k, Y_k, J_k = _evaluate(p, q, estimator)
            except ValueError as exc:
                return finish(
                    "numerical",
                    f"iteration {k}: LQG design failed at q = {_fmt(q)} ({exc}); "
                    "returning the previous iterate",
                    des,
                    cov,
                    Y,
                    J,
                    history[-1][0],
                    k - 1,
                    history,
                )
            des, cov, Y, J = des_k, cov_k, Y_k, J_k
        history.append((q.copy(), Y.copy()))
        ratio = Y / ybar
        active_ok = np.abs(ratio - 1.0) <= tol
        slack_ok = (ratio <= 1.0) & (q * ybar <= tol * J)
        if np.all(ratio <= 1.0 + tol) and np.all(active_ok | slack_ok):
            n_act = int(np.sum(active_ok))
            return finish(
                "converged",
                f"converged in {k} iterations: {n_act} of {ny} constraint(s) "
                f"active, max Y/ybar = {np.max(ratio):.6f}",
                des,
                cov,
                Y,
                J,
                q,
                k,
                history,
            )
        violated = ratio > 1.0 + tol
        at_cap = violated & (q >= q_max * (1 - 1e-12))
        if np.any(at_cap):
            i = int(np.flatnonzero(at_cap)[0])
            return finish(
                "infeasible",
                _infeasible_message(i, ny, ybar, Y, q_max),
                des,
                cov,
                Y,
                J,
                q,
                k,
                history,
            )
        # early detection: extrapolate log Y_i against log q_i from the last two iterates
        if k >= 2 and np.any(violated) and k - last_probe >= _PROBE_EVERY:
            q_prev, Y_prev = history[-2]
            suspicious = []
            for i in np.flatnonzero(violated):
                dlq = math.log(q[i]) - math.log(q_prev[i])
                if dlq <= 0:
                    continue
                slope = (math.log(Y[i]) - math.log(Y_prev[i])) / dlq
                needed = (
                    math.inf
                    if slope >= -1e-12
                    else math.log(q[i]) + math.log(ybar[i] / Y[i]) / slope
                )
                if needed > math.log(q_max[i]):
                    suspicious.append(int(i))
            for i in suspicious:
                last_probe = k
                q_probe = q * 1e-8  # output i (nearly) alone, at its largest weight
                q_probe[i] = q_max[i]
                try:
                    _, _, Y_probe, _ = _evaluate(p, q_probe, estimator)
                except ValueError:
                    continue  # e.g. y_i alone does not detect a marginal mode
                if Y_probe[i] > ybar[i] * (1.0 + tol):
                    return finish(
                        "infeasible",
                        _infeasible_message(i, ny, ybar, Y_probe, q_max)
                        + f" (probe at iteration {k}, other weights x 1e-8)",
                        des,
                        cov,
                        Y,
                        J,
                        q,
                        k,
                        history,
                    )
                probed_ok = k
        q = np.clip(q * ratio**n_exp, q_floor, q_max)
    extra = (
        ""
        if probed_ok is None
        else f"; the probe at iteration {probed_ok} found the bounds reachable"
    )
    return finish(
        "max_iter",
        f"not converged in {max_iter} iterations: max Y/ybar = "
        f"{np.max(Y / ybar):.6f}, q = {_fmt(history[-1][0])}{extra}",
        des,
        cov,
        Y,
        J,
        history[-1][0],
        max_iter,
        history,
    )


def _infeasible_message(i: int, ny: int, ybar, Y, q_max) -> str:
    label = "ybar" if ny == 1 else f"ybar[{i}]"
    return (
        f"{label} = {ybar[i]:.6g}: infeasible: Y[{i}] = {Y[i]:.6g} > ybar at q[{i}] = q_max = "
        f"{q_max[i]:.3g} (the smallest variance reachable is above the bound, or needs q > q_max)"
    )
