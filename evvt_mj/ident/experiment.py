# evvt_mj.ident.experiment: the closed-loop identification experiment of Sec. 6-7.1, Table 5.
"""Closed-loop identification of the EVVT, as on the bench (Sec. 6-7.1, Table 5).

Experiment (:func:`run_experiment`): the proportional controller K = 0.07 [bench unit
per crank deg] with the engine-speed feedforward (55) closes the loop; the reference is
the inverse PRBS of order 13 (eqs. (45)-(51)), 10 crank deg about 20 deg from the most
retarded stop, one level every 5 ms (2 x 8191 samples = 81.91 s; Table 5 prints
81.88 s); the cam phase is measured by the 4-slot sensor, i.e. every 30 ms at 1000 rpm
and every 20 ms at 1500 rpm (Table 5's output samples).  The slots are aligned to pass
half a control period after the control instants (``sensor.offset_deg``; the bench's
real-time controller is not synchronised with the camshaft either).

Identification (:func:`identify_experiment`):

1. the fast-rate Markov parameters of the closed loop H (reference -> measured phase)
   by least squares on the slow output samples (``evvt_mj.ident.qmarkov``, the project's
   treatment of the multirate case); Table 5's 100 Markov parameters are read at the
   output rate, i.e. 3 s (1000 rpm) or 2 s (1500 rpm) of impulse response, 600 or 400
   parameters on the 5 ms grid;
2. the q-Markov COVER realisation of H, order 4 (Table 5), discrete time, 5 ms;
3. the plant by eq. (44), G = H / ((1 - H) K), reduced to order 4 by balanced
   truncation of its stable part (its slow pole near z = 1, the phaser's integrator
   as identified, is kept out of the truncation);
4. G converted to continuous time (inverse bilinear map, :func:`d2c_tustin`) for the
   comparison with (56) and with the preset's own transfer function.

Signals are deviations from their means (the inverse PRBS is zero-mean; the closed
loop integrates, so the mean output is the mean reference plus the sensor's constant
offset from the cam ripple).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import control as ct
import numpy as np

from ..closedloop import run_closed_loop
from ..params import EVVTParams
from .prbs import inverse_prbs
from .cover import identify
from .reduction import indirect_closed_loop
from ..references import Samples, crank_rate_deg_s

__all__ = ["ID_KP", "ID_AMPLITUDE_DEG", "ID_CENTRE_DEG", "ID_ORDER", "SAMPLE_S", "ID_MARKOV_OUTPUT",
           "Experiment", "Identified", "prbs_reference", "run_experiment",
           "identify_experiment", "d2c_tustin", "design_plant", "describe_tf"]

#: Table 5 / Sec. 7.1: proportional gain [bench unit per crank deg].
ID_KP = 0.07
#: Inverse PRBS amplitude and centre [crank deg from the most retarded stop].
ID_AMPLITUDE_DEG = 10.0
ID_CENTRE_DEG = 20.0
#: PRBS order (Table 5).
ID_ORDER = 13
#: Input sample = control period [s] (Table 5).
SAMPLE_S = 0.005
#: Markov parameters counted at the output rate (Table 5: 100 at 1000 and 1500 rpm).
ID_MARKOV_OUTPUT = 100


def prbs_reference(order: int = ID_ORDER, amplitude_deg: float = ID_AMPLITUDE_DEG,
                   centre_deg: float = ID_CENTRE_DEG, sample_s: float = SAMPLE_S) -> Samples:
    """The identification reference: one period of the inverse PRBS of ``order``,
    +-``amplitude_deg`` about ``centre_deg`` [crank deg], one level per ``sample_s`` [s],
    starting one engine cycle after the run's start."""
    return Samples(initial_deg=centre_deg, start_cycle=1.0,
                   values=tuple(inverse_prbs(order, amplitude_deg)), sample_s=sample_s,
                   name=f"inverse PRBS order {order}")


@dataclass
class Experiment:
    """Data of one identification run.

    Attributes
    ----------
    rpm : float
    u : ndarray
        Reference deviation at each 5 ms sample of the PRBS [crank deg].
    y : ndarray
        Measured phase deviation at each sensor event inside the PRBS [crank deg].
    y_index : ndarray of int
        Index into ``u`` of the 5 ms interval each event fell in.
    output_sample_s : float
        Mean interval between the events [s].
    kp : float
        Controller gain [bench unit per crank deg]; ``unit_deg_s`` its unit [deg/s].
    run : ClosedLoopRun
    """

    rpm: float
    u: np.ndarray
    y: np.ndarray
    y_index: np.ndarray
    output_sample_s: float
    kp: float
    unit_deg_s: float
    params: EVVTParams = field(repr=False)
    run: object = field(repr=False)

    @property
    def duration_s(self) -> float:
        return len(self.u) * SAMPLE_S


def run_experiment(params: EVVTParams, rpm: float, kp: float = ID_KP,
                   unit_deg_s: float | None = None, order: int = ID_ORDER,
                   amplitude_deg: float = ID_AMPLITUDE_DEG, centre_deg: float = ID_CENTRE_DEG,
                   plant: str = "mujoco") -> Experiment:
    """Run the Table 5 experiment on a plant.

    Parameters
    ----------
    params : EVVTParams
        The preset (bench or paper).
    rpm : float
        Engine speed [rpm].
    kp : float
        Proportional gain [bench unit per crank deg] (0.07).
    unit_deg_s : float, optional
        Carrier speed of one bench unit [deg/s]; default
        ``controllers.units.DEG_S_PER_BENCH_UNIT``.
    order, amplitude_deg, centre_deg
        The inverse PRBS (order 13, 10 deg about 20 deg).
    plant : {'mujoco', 'analytic'}
    """
    from controllers import DEG_S_PER_BENCH_UNIT, bench_p

    unit = DEG_S_PER_BENCH_UNIT if unit_deg_s is None else float(unit_deg_s)
    ref = prbs_reference(order, amplitude_deg, centre_deg)
    t0 = ref.start_crank_deg / crank_rate_deg_s(rpm)
    if abs(t0 / SAMPLE_S - round(t0 / SAMPLE_S)) > 1e-9:
        raise ValueError(f"rpm = {rpm!r}: one engine cycle ({t0:.6g} s) must be a whole "
                         f"number of {SAMPLE_S} s samples so the PRBS starts on a sample")
    n = len(ref.values)
    # the sensor's slots pass half a control period after the control instants (at the
    # held phase): events exactly on the 5 ms grid would fall on either side of a control
    # update as the phase moves, and the sampled loop would change from event to event
    w = crank_rate_deg_s(rpm)
    offset = (0.5 * SAMPLE_S * w) % params.sensor.pitch_deg
    params = params.replace(sensor__offset_deg=offset)
    run = run_closed_loop(bench_p(kp=kp, unit_deg_s=unit), ref, params, rpm=rpm, plant=plant,
                          duration_s=t0 + n * SAMPLE_S, initial_phase_deg=centre_deg)
    u = np.asarray(ref.values, dtype=float)
    ev = run.events
    m = (ev[:, 0] > t0) & (ev[:, 0] <= t0 + n * SAMPLE_S)
    te, meas = ev[m, 0], ev[m, 2]
    idx = np.minimum(np.floor((te - t0) / SAMPLE_S + 1e-9).astype(int), n - 1)
    y = meas - np.mean(meas)
    return Experiment(float(rpm), u - np.mean(u), y, idx, float(np.mean(np.diff(te))), kp, unit,
                      params, run)


def d2c_tustin(sys) -> ct.TransferFunction:
    """Continuous-time equivalent of a discrete SISO system by the inverse bilinear map
    z = (1 + s T/2) / (1 - s T/2) [same units].

    Unlike the zero-order-hold inverse it exists for poles on the negative real axis
    (the sampled loop's fast modes); for the slow poles of interest (|s| T << 1) the two
    agree to (|s| T)^2 / 12 (0.03 % at 11 rad/s and 5 ms)."""
    tf = ct.tf(sys)
    T = float(tf.dt)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    n = max(len(num), len(den)) - 1
    P = np.polynomial.polynomial
    plus, minus = np.array([1.0, T / 2]), np.array([1.0, -T / 2])   # ascending powers of s

    def sub(c):                    # c: descending powers of z, degree <= n
        c = np.concatenate([np.zeros(n + 1 - len(c)), c])[::-1]     # ascending, length n+1
        out = np.zeros(n + 1)
        for k, ck in enumerate(c):
            term = P.polymul(P.polypow(plus, k), P.polypow(minus, n - k))
            out[:len(term)] += ck * term
        return out[::-1]           # descending powers of s

    nc, dc = sub(num), sub(den)
    nc = np.trim_zeros(np.where(np.abs(nc) < 1e-14 * np.max(np.abs(nc)), 0.0, nc), "f")
    return ct.tf(nc / dc[0], dc / dc[0])


def design_plant(sys, omega_max: float = math.pi / SAMPLE_S):
    """The identified plant made ready for a design: its strictly proper part of the
    modes with |pole| <= ``omega_max`` [rad/s] (default the 5 ms Nyquist frequency).

    The continuous model of an identified G has a small feedthrough (the Tustin map) and,
    at times, a far pole (a discrete pole near z = -1, the sampled loop's, not the
    actuator's); :func:`controllers.occ.occ_design` needs a strictly proper plant and a
    stabilisable one.  The slow block of an ordered real Schur form is decoupled by a
    Sylvester equation and kept; the fast modes and D are dropped.

    Returns
    -------
    (control.StateSpace, list of complex, float)
        The plant, the dropped poles [rad/s] and the dropped D.
    """
    from scipy.linalg import schur, solve_sylvester

    full = ct.ss(sys)
    A, B, C = (np.asarray(m, dtype=float) for m in (full.A, full.B, full.C))
    d = float(np.asarray(full.D)[0, 0])
    T, Z, k = schur(A, output="real", sort=lambda re, im: abs(complex(re, im)) <= omega_max)
    if k == A.shape[0]:
        return ct.ss(A, B, C, np.zeros((1, 1))), [], d
    fast = [complex(v) for v in np.linalg.eigvals(T[k:, k:])]
    X = solve_sylvester(T[:k, :k], -T[k:, k:], -T[:k, k:])   # As X - X Af + A12 = 0
    Bt, Ct = Z.T @ B, C @ Z
    Bs = Bt[:k] - X @ Bt[k:]
    return ct.ss(T[:k, :k], Bs, Ct[:, :k], np.zeros((1, 1))), fast, d


def describe_tf(sys) -> dict:
    """Poles, zeros, gains and coefficients of a SISO continuous system, for reports.

    ``dc_gain`` is the value at s = 0 (inf with an integrator); ``velocity_gain`` is
    lim s G(s) for a system with one integrator (else NaN)."""
    tf = ct.tf(sys)
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    num = num / den[0]
    den = den / den[0]
    poles, zeros = np.roots(den), np.roots(num) if len(num) > 1 else np.array([])
    dc = num[-1] / den[-1] if den[-1] != 0 else math.inf
    vel = num[-1] / den[-2] if abs(den[-1]) < 1e-9 * np.max(np.abs(den)) else math.nan
    srt = lambda z: sorted((complex(v) for v in z), key=lambda c: (abs(c), c.imag))  # noqa: E731
    return {"num": num.tolist(), "den": den.tolist(),
            "poles": [[c.real, c.imag] for c in srt(poles)],
            "zeros": [[c.real, c.imag] for c in srt(zeros)],
            "dc_gain": float(dc), "velocity_gain": float(vel)}


@dataclass
class Identified:
    """Result of :func:`identify_experiment`.

    Attributes
    ----------
    closed_loop : control.StateSpace
        H, reference -> phase, discrete (5 ms), order ``order``.
    plant_discrete : control.StateSpace
        G by eq. (44), discrete, reduced to ``order``.
    plant : control.TransferFunction
        G in continuous time [crank deg per bench unit].
    auto_order : int
        The order the singular-value rule picks for H (for the report).
    singular_values : ndarray
    n_markov : int
        Fast-rate Markov parameters used.
    residual_ratio : float
        ||y - H u|| / ||y|| of the least-squares fit.
    """

    closed_loop: ct.StateSpace
    plant_discrete: ct.StateSpace
    plant: ct.StateSpace
    order: int
    auto_order: int
    singular_values: np.ndarray
    n_markov: int
    residual_ratio: float
    experiment: Experiment = field(repr=False)


def identify_experiment(exp: Experiment, order: int = 4, n_markov_output: int | None = None
                        ) -> Identified:
    """Identify H and G (eq. (44)) from an :class:`Experiment`.

    Parameters
    ----------
    exp : Experiment
    order : int
        Model order of H and of G (Table 5: 4).
    n_markov_output : int, optional
        Markov parameters counted at the output rate (Table 5: 100); the fast-rate
        number is this times output / input sample period.
    """
    nmo = ID_MARKOV_OUTPUT if n_markov_output is None else int(n_markov_output)
    ratio = max(1, int(round(exp.output_sample_s / SAMPLE_S)))
    n_markov = nmo * ratio
    auto = identify(exp.u, exp.y, SAMPLE_S, n_markov=n_markov, y_index=exp.y_index)
    fit = identify(exp.u, exp.y, SAMPLE_S, n_markov=n_markov, y_index=exp.y_index,
                   n_states=order)
    G = indirect_closed_loop(fit.sys, exp.kp, order=order)
    return Identified(fit.sys, G, d2c_tustin(G), order, auto.order, np.asarray(auto.singular_values),
                      n_markov, float(fit.residual_ratio), exp)

