# controllers.occ._problem: validation of the OCC / LQG inputs into one _Problem (private).
"""Input validation shared by :mod:`controllers.occ.lqgdesign` and :mod:`controllers.occ.design`.

:func:`_problem` checks the plant and the weights (shapes, finiteness, symmetry,
definiteness) and the structure (stabilisability of (A, B), detectability of (M, A), no
mode on the stability boundary left unexcited by the process noise) and returns a
:class:`_Problem`.  Every failure is a ``ValueError`` naming the field, the value and the
rule.
"""

from __future__ import annotations

import dataclasses
import math
import numbers

import control as ct
import numpy as np

from ..base import check_positive

_RANK_TOL = 1e-9  # relative singular-value tolerance of the PBH tests
_BOUNDARY_TOL = 1e-9  # relative distance of an eigenvalue to the stability boundary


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
                raise ValueError(
                    f"{name} has shape {arr.shape}: must be "
                    f"{tuple('any' if s is None else s for s in shape)}"
                )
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
        raise ValueError(
            f"plant = {plant!r}: must be a control.StateSpace or control.TransferFunction"
        )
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
        raise ValueError(
            f"plant.D = {_fmt(plant.D)}: must be zero (strictly proper plant: no "
            "feedthrough from u to the outputs)"
        )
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
        raise ValueError(
            f"plant.B: (A, B) is not stabilisable: mode(s) {_fmt(bad)} {region} "
            "are uncontrollable from u"
        )
    bad = _modes(p.A.T, p.M.T, p.discrete, "unstable")
    if bad:
        raise ValueError(
            f"M: (M, A) is not detectable: mode(s) {_fmt(bad)} {region} "
            "are unobservable from the measurement z"
        )
    bad = _modes(p.A, p.D, p.discrete, "boundary")
    if bad:
        raise ValueError(
            f"D: mode(s) {_fmt(bad)} {boundary} are not excited by the process "
            "noise (D); the estimator Riccati equation has no stabilising solution"
        )


def _check_ybar(ybar, ny: int) -> np.ndarray:
    if isinstance(ybar, numbers.Real) and not isinstance(ybar, bool):
        if ny != 1:
            raise ValueError(
                f"ybar = {ybar!r}: must have {ny} entries (one per performance output)"
            )
        if not math.isfinite(ybar) or ybar <= 0:
            raise ValueError(f"ybar = {ybar!r}: must be a finite number > 0")
        return np.array([float(ybar)])
    try:
        arr = np.array(ybar, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"ybar = {ybar!r}: must be a number or a vector") from None
    if arr.size != ny:
        raise ValueError(
            f"ybar has {arr.size} entries: must have {ny} (one per performance output)"
        )
    for i, value in enumerate(arr.tolist()):
        if not math.isfinite(value) or value <= 0:
            raise ValueError(f"ybar[{i}] = {value!r}: must be a finite number > 0")
    return arr


_positive = check_positive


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
