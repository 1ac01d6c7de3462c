# evvt_mj.studies.occstudy: re-derive the paper's OCC controllers (42) and (59) with controllers.occ.
"""Which output variance bound reproduces the paper's OCC controllers?

The paper gives the plant and the weights of its OCC designs but not the bound Ybar:
simulation study, plant (40) with Wp = 2, V = 0.01, R = 1 (eq. (41)) -> K(s) of eq. (42);
bench, plant (56) with Wp = 1, V = 0.01, R = 1 (eq. (58)) -> K(s) of eq. (59).
:func:`fit_ybar` runs :func:`controllers.occ.occ_design` (continuous time, one output: the
cam phase) over a bracketed 1-D search on log10 ybar and keeps the bound whose controller
is closest to the printed one by the largest Bode magnitude difference over
0.1-1000 rad/s (400 log-spaced points, :data:`FIT_OMEGA`).

Noise reading: the process noise enters at the plant input (D = B: the carrier speed
command of (40), the bench input of (56)): of the two readings :func:`noise_input_readings`
compares, it is the one that reproduces (42) and (59) at the best bound; noise on every
state of the canonical realisation (D = I) misses both by several dB.

Units: (40) from deg/s to crank deg, (42) crank deg -> deg/s, ybar in crank deg^2;
(56) from the paper's bench input unit (printed "1000 rpm") to crank deg, (59) the
inverse, ybar in crank deg^2.  The weights are continuous-time intensities as printed;
everything stays in the paper's units (no conversion to deg/s for the bench).
"""

from __future__ import annotations

import dataclasses
import math

import control as ct
import numpy as np
from scipy.optimize import minimize_scalar

from controllers.occ import OCCResult, closed_loop_covariance, lqg, occ_design
from controllers.presets import BENCH_OCC_DEN, BENCH_OCC_NUM, PAPER_OCC_DEN, PAPER_OCC_NUM

from ..analysis import lti
from ..params.presets import paper
from ..physics.analytic import plant_ss
from .benchdata import CP_57, DEN_56, NUM_56

__all__ = [
    "PAPER_WEIGHTS",
    "BENCH_WEIGHTS",
    "BENCH_NUM_56",
    "BENCH_DEN_56",
    "BENCH_CP_57",
    "PLANT_40_PRINTED",
    "FIT_OMEGA",
    "OCC_EXPONENT",
    "OCC_TOL",
    "OCCFit",
    "paper_plant_40",
    "bench_plant_56",
    "paper_target_tf",
    "bench_target_tf",
    "bode_difference",
    "fit_ybar",
    "paper_occ_fit",
    "bench_occ_fit",
    "noise_input_readings",
]

#: Eq. (41): process noise intensity Wp [(deg/s)^2 s], measurement noise V [deg^2 s], R [-].
PAPER_WEIGHTS = {"Wp": 2.0, "V": 0.01, "R": 1.0}
#: Eq. (58): the bench's weights, in the bench's units (1000 rpm, crank deg).
BENCH_WEIGHTS = {"Wp": 1.0, "V": 0.01, "R": 1.0}
#: Eq. (56) numerator and denominator [crank deg per bench unit] and eq. (57)'s printed
#: output row, from evvt_mj.studies.benchdata (one copy of the paper's numbers).
BENCH_NUM_56, BENCH_DEN_56, BENCH_CP_57 = NUM_56, DEN_56, CP_57
#: Eq. (40) as printed (A, B, C), controllable canonical form.
PLANT_40_PRINTED = (
    (
        (-1455.0, -23023.0, -2250.0, 0.0),
        (1.0, 0.0, 0.0, 0.0),
        (0.0, 1.0, 0.0, 0.0),
        (0.0, 0.0, 1.0, 0.0),
    ),
    ((1.0,), (0.0,), (0.0,), (0.0,)),
    ((0.0, 8100.0, 135130.0, 13500.0),),
)
#: Frequencies of the fit criterion [rad/s]: 0.1-1000, 400 log-spaced points.
FIT_OMEGA = np.logspace(-1.0, 3.0, 400)
#: OCC update exponent and tolerance of every design here (faster than the default on
#: both studies; see controllers.occ.DEFAULT_EXPONENT; ``evvt design-occ`` prints the
#: iterations).
OCC_EXPONENT = 2.0
OCC_TOL = 1e-6
#: Search brackets on ybar [crank deg^2] used by the two studies.
PAPER_BRACKET = (1.0, 1e3)
BENCH_BRACKET = (10.0, 1e4)


@dataclasses.dataclass(frozen=True)
class OCCFit:
    """The OCC design closest to a printed controller.

    Attributes
    ----------
    name : str
        Label of the study.
    ybar : float
        Best output variance bound [(output unit)^2, crank deg^2 here].
    q : float
        Output weight of that design (the multiplier of the constraint).
    iterations : int
        OCC iterations of the final design.
    controller_tf : control.TransferFunction
        The designed K(s) (error -> command, the paper's convention).
    target_tf : control.TransferFunction
        The printed K(s).
    omega : numpy.ndarray
        Frequencies of the comparison [rad/s].
    mag_db, phase_deg : numpy.ndarray
        Bode magnitude [dB] and unwrapped phase [deg] of the design.
    target_mag_db, target_phase_deg : numpy.ndarray
        The same for the printed controller.
    max_mag_db : float
        max over omega of |mag_db - target_mag_db| [dB] (the fit criterion).
    max_phase_deg : float
        max over omega of the phase difference, wrapped to +-180 [deg].
    Y : float
        Achieved output variance (= ybar within the OCC tolerance).
    J : float
        Achieved control variance trace(R U).
    closed_loop_poles : numpy.ndarray
        Poles of the plant with u = K (r - y).
    closed_loop_stable : bool
        All of them in the open left half-plane.
    at_bracket_edge : bool
        The best ybar is at an end of the search bracket (widen it).
    occ : OCCResult
        The full result of the final design.
    """

    name: str
    ybar: float
    q: float
    iterations: int
    controller_tf: ct.TransferFunction
    target_tf: ct.TransferFunction
    omega: np.ndarray
    mag_db: np.ndarray
    phase_deg: np.ndarray
    target_mag_db: np.ndarray
    target_phase_deg: np.ndarray
    max_mag_db: float
    max_phase_deg: float
    Y: float
    J: float
    closed_loop_poles: np.ndarray
    closed_loop_stable: bool
    at_bracket_edge: bool
    occ: OCCResult


def paper_plant_40(printed: bool = False) -> ct.StateSpace:
    """Plant (40): carrier speed command [deg/s] -> cam phase [crank deg], continuous time.

    Parameters
    ----------
    printed : bool, optional
        False (default): built from the parameter set, ``analytic.plant_ss(paper())``
        (A[0] = -[1455, 23022.5, 2250, 0], C = [0, 8100, 135135, 13500]).  True: the
        matrices as printed in (40) (23023 and 135130, rounded).
    """
    if printed:
        A, B, C = (np.array(m, dtype=float) for m in PLANT_40_PRINTED)
        return ct.ss(A, B, C, np.zeros((1, 1)))
    sys = plant_ss(paper())
    C = np.array(sys.C, dtype=float)
    C[np.abs(C) < 1e-9 * np.max(np.abs(C))] = 0.0  # round-off of the canonical form
    return ct.ss(np.array(sys.A, dtype=float), np.array(sys.B, dtype=float), C, np.zeros((1, 1)))


def bench_plant_56(output_row: str = "56") -> ct.StateSpace:
    """Bench plant (56) in companion form: bench input [paper's unit] -> cam phase [crank deg].

    Has the unstable slow pole pair 0.19 +- 0.17j (the identified model).

    Parameters
    ----------
    output_row : {"56", "57"}
        "56" (default): C = the numerator of (56); "57": C = Cp as printed in (57).
    """
    if output_row not in ("56", "57"):
        raise ValueError(f"output_row = {output_row!r}: must be '56' or '57'")
    n = len(BENCH_DEN_56) - 1
    A = np.zeros((n, n))
    A[0, :] = -np.array(BENCH_DEN_56[1:], dtype=float)
    A[1:, :-1] = np.eye(n - 1)
    B = np.eye(n)[:, :1]
    C = np.array([BENCH_NUM_56 if output_row == "56" else BENCH_CP_57], dtype=float)
    return ct.ss(A, B, C, np.zeros((1, 1)))


def paper_target_tf() -> ct.TransferFunction:
    """K(s) of eq. (42) [deg/s per crank deg]."""
    return ct.tf(list(PAPER_OCC_NUM), list(PAPER_OCC_DEN))


def bench_target_tf() -> ct.TransferFunction:
    """K(s) of eq. (59) [bench input unit per crank deg]."""
    return ct.tf(list(BENCH_OCC_NUM), list(BENCH_OCC_DEN))


def bode_difference(sys, target, omega=None):
    """:func:`evvt_mj.analysis.lti.bode_difference` (max dB, max deg) over ``omega`` [rad/s],
    default :data:`FIT_OMEGA`."""
    return lti.bode_difference(sys, target, FIT_OMEGA if omega is None else omega)


def fit_ybar(
    plant,
    target,
    Wp,
    V,
    R,
    D=None,
    bracket=PAPER_BRACKET,
    omega=None,
    n_grid: int = 9,
    exponent: float = OCC_EXPONENT,
    tol: float = OCC_TOL,
    name: str = "",
) -> OCCFit:
    """Find the ybar whose OCC controller is closest to ``target`` (max Bode dB difference).

    A grid of ``n_grid`` log-spaced bounds over ``bracket`` locates the best one, then a
    bounded scalar search (``scipy.optimize.minimize_scalar``) on log10 ybar refines it
    between the neighbouring grid points.  Bounds whose design does not converge count
    as infinitely far.

    Parameters
    ----------
    plant : control.StateSpace
        Continuous-time SISO plant.
    target : control.LTI
        The printed controller (error -> command).
    Wp, V, R, D
        OCC weights and noise input (see :func:`controllers.occ.occ_design`).
    bracket : (float, float)
        0 < lower < upper bound on ybar [(output unit)^2].
    omega : array, optional
        Frequencies of the criterion [rad/s]; default :data:`FIT_OMEGA`.
    n_grid : int
        Grid points, >= 3.
    exponent, tol
        Passed to ``occ_design`` (:data:`OCC_EXPONENT`, :data:`OCC_TOL`).
    name : str
        Label.

    Returns
    -------
    OCCFit

    Raises
    ------
    ValueError
        A bad bracket or grid, or no converged design in the bracket.
    """
    lo, hi = bracket
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"bracket = {bracket!r}: must be (lower, upper) with 0 < lower < upper")
    if not isinstance(n_grid, int) or n_grid < 3:
        raise ValueError(f"n_grid = {n_grid!r}: must be an integer >= 3")
    omega = FIT_OMEGA if omega is None else np.asarray(omega, dtype=float)
    ref = lti.frequency_response(target, omega)

    warm = {}  # log10 ybar -> converged q (warm start of the next design)

    def design(log_ybar):
        q0 = warm[min(warm, key=lambda x: abs(x - log_ybar))] if warm else None
        res = occ_design(plant, 10.0**log_ybar, Wp, V, R, D=D, q0=q0, exponent=exponent, tol=tol)
        if res.converged:
            warm[log_ybar] = res.q.copy()
        return res

    def criterion(log_ybar):
        res = design(log_ybar)
        if not res.converged:
            return math.inf
        return float(
            np.max(
                np.abs(
                    20.0 * np.log10(np.abs(lti.frequency_response(res.controller_tf, omega) / ref))
                )
            )
        )

    grid = np.linspace(math.log10(lo), math.log10(hi), n_grid)
    values = np.array([criterion(g) for g in grid])
    if not np.any(np.isfinite(values)):
        raise ValueError(f"bracket = {bracket!r}: no ybar in it gave a converged OCC design")
    i = int(np.argmin(values))
    best_x, best_f = grid[i], values[i]
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]
    opt = minimize_scalar(criterion, bounds=(a, b), method="bounded", options={"xatol": 1e-4})
    if opt.fun < best_f:
        best_x, best_f = float(opt.x), float(opt.fun)
    res = occ_design(plant, 10.0**best_x, Wp, V, R, D=D, exponent=exponent, tol=tol)  # cold start
    h = lti.frequency_response(res.controller_tf, omega)
    max_db, max_deg = bode_difference(res.controller_tf, target, omega)
    loop = ct.feedback(ct.series(res.controller_ss, ct.ss(plant)), 1)
    poles = np.asarray(ct.poles(loop))
    edge = bool(abs(best_x - grid[0]) < 1e-3 or abs(best_x - grid[-1]) < 1e-3)
    return OCCFit(
        name=name,
        ybar=10.0**best_x,
        q=float(res.q[0]),
        iterations=res.iterations,
        controller_tf=res.controller_tf,
        target_tf=target,
        omega=omega,
        mag_db=20.0 * np.log10(np.abs(h)),
        phase_deg=np.degrees(np.unwrap(np.angle(h))),
        target_mag_db=20.0 * np.log10(np.abs(ref)),
        target_phase_deg=np.degrees(np.unwrap(np.angle(ref))),
        max_mag_db=max_db,
        max_phase_deg=max_deg,
        Y=float(res.Y[0]),
        J=res.J,
        closed_loop_poles=poles,
        closed_loop_stable=bool(np.all(poles.real < 0)),
        at_bracket_edge=edge,
        occ=res,
    )


def paper_occ_fit(printed_plant: bool = False, **kwargs) -> OCCFit:
    """Plant (40) + weights (41), D = B, against (42).

    ``evvt design-occ --plant paper`` prints the best ybar, its weight q and the largest
    differences to (42) over 0.1-1000 rad/s.

    Parameters
    ----------
    printed_plant : bool
        Use the matrices as printed in (40) (see :func:`paper_plant_40`).
    **kwargs
        Passed to :func:`fit_ybar` (e.g. ``bracket``, ``omega``).
    """
    kwargs.setdefault("bracket", PAPER_BRACKET)
    kwargs.setdefault("name", "plant (40), weights (41) vs K(s) of (42)")
    return fit_ybar(paper_plant_40(printed_plant), paper_target_tf(), **PAPER_WEIGHTS, **kwargs)


def bench_occ_fit(output_row: str = "56", **kwargs) -> OCCFit:
    """Plant (56) + weights (58), D = B, against (59).

    ``evvt design-occ --plant bench`` prints the best ybar, its weight q and the largest
    differences to (59) over 0.1-1000 rad/s.

    Parameters
    ----------
    output_row : {"56", "57"}
        Output row of the plant (see :func:`bench_plant_56`).
    **kwargs
        Passed to :func:`fit_ybar`.
    """
    kwargs.setdefault("bracket", BENCH_BRACKET)
    kwargs.setdefault("name", "plant (56), weights (58) vs K(s) of (59)")
    return fit_ybar(bench_plant_56(output_row), bench_target_tf(), **BENCH_WEIGHTS, **kwargs)


def noise_input_readings(study: str = "paper", log_q=(-8.0, 8.0), n_grid: int = 65) -> dict:
    """Best fit of each reading of the process-noise input D, by a scan of the LQG weight q.

    With one constraint the OCC optimum is the LQG controller of some q, so scanning
    log10 q (grid of ``n_grid`` points over ``log_q``, then a bounded scalar search)
    covers the same controllers as scanning ybar, at one Riccati solution per point.
    Readings: "input" (D = B: noise added to the plant input) and "states" (D = I: white
    noise of intensity Wp on every state of the companion realisation).

    Parameters
    ----------
    study : {"paper", "bench"}
    log_q : (float, float)
        Range of log10 q scanned.
    n_grid : int
        Grid points.

    Returns
    -------
    dict
        reading -> (max_mag_db, max_phase_deg, q, Y), Y = the output variance of that
        design, i.e. the ybar that would produce it [crank deg^2].
    """
    if study == "paper":
        plant, target, w = paper_plant_40(), paper_target_tf(), PAPER_WEIGHTS
    elif study == "bench":
        plant, target, w = bench_plant_56(), bench_target_tf(), BENCH_WEIGHTS
    else:
        raise ValueError(f"study = {study!r}: must be 'paper' or 'bench'")
    ref = lti.frequency_response(target, FIT_OMEGA)
    out = {}
    for reading, D in (
        ("input", np.asarray(plant.B, dtype=float)),
        ("states", np.eye(plant.nstates)),
    ):

        def criterion(x, D=D):
            des = lqg(plant, 10.0**x, w["R"], w["Wp"], w["V"], D=D)
            return float(
                np.max(
                    np.abs(
                        20.0
                        * np.log10(
                            np.abs(lti.frequency_response(des.controller_ss, FIT_OMEGA) / ref)
                        )
                    )
                )
            )

        grid = np.linspace(log_q[0], log_q[1], n_grid)
        values = [criterion(x) for x in grid]
        i = int(np.argmin(values))
        opt = minimize_scalar(
            criterion,
            bounds=(grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]),
            method="bounded",
            options={"xatol": 1e-5},
        )
        x = float(opt.x) if opt.fun < values[i] else float(grid[i])
        des = lqg(plant, 10.0**x, w["R"], w["Wp"], w["V"], D=D)
        cov = closed_loop_covariance(plant, des.controller_ss, w["Wp"], w["V"], D=D)
        db, deg = bode_difference(des.controller_ss, target)
        out[reading] = (db, deg, 10.0**x, float(cov.Y[0, 0]))
    return out
