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
   by least squares on the slow output samples (``evvt_mj.ident.markov``, the project's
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

from ..analysis.lti import d2c_tustin, describe_tf
from ..params.groups import EVVTParams
from ..sim.closedloop import run_closed_loop
from ..sim.references import Samples, crank_rate_deg_s
from .cover import identify
from .prbs import inverse_prbs
from .reduction import indirect_closed_loop

__all__ = [
    "ID_KP",
    "ID_AMPLITUDE_DEG",
    "ID_CENTRE_DEG",
    "ID_ORDER",
    "SAMPLE_S",
    "ID_MARKOV_OUTPUT",
    "Experiment",
    "Identified",
    "prbs_reference",
    "run_experiment",
    "identify_experiment",
    "d2c_tustin",
    "design_plant",
    "describe_tf",
    "prbs_length_s",
    "check_rpm",
    "markov_output_count",
    "identify_at",
]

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


def prbs_reference(
    order: int = ID_ORDER,
    amplitude_deg: float = ID_AMPLITUDE_DEG,
    centre_deg: float = ID_CENTRE_DEG,
    sample_s: float = SAMPLE_S,
) -> Samples:
    """The identification reference: one period of the inverse PRBS of ``order``,
    +-``amplitude_deg`` about ``centre_deg`` [crank deg], one level per ``sample_s`` [s],
    starting one engine cycle after the run's start."""
    return Samples(
        initial_deg=centre_deg,
        start_cycle=1.0,
        values=tuple(inverse_prbs(order, amplitude_deg)),
        sample_s=sample_s,
        name=f"inverse PRBS order {order}",
    )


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


def prbs_length_s(order: int = ID_ORDER) -> float:
    """Length of one period of the inverse PRBS of ``order`` [s]: 2 (2^n - 1) samples of
    :data:`SAMPLE_S` (order 13: 81.91 s; Table 5 prints 81.88 s)."""
    return 2 * (2**order - 1) * SAMPLE_S


def check_rpm(rpm: float) -> None:
    """Raise ``ValueError`` unless one engine cycle at ``rpm`` [rpm] is a whole number of
    5 ms samples (the PRBS starts one engine cycle into the run, on a sample)."""
    cycle_s = 120.0 / rpm
    cycles = cycle_s / SAMPLE_S
    if abs(cycles - round(cycles)) > 1e-9:
        raise ValueError(
            f"rpm = {rpm:g}: one engine cycle ({cycle_s:.6g} s) must be a whole "
            f"number of {SAMPLE_S * 1e3:g} ms samples (24000 / rpm an integer, e.g. "
            "1000, 1500, 2000)"
        )


def markov_output_count(
    requested: int | None, prbs_order: int, rpm: float, slots: int
) -> tuple[int, bool]:
    """Markov parameters at the output rate for one experiment, and whether the default
    was lowered.

    The inverse PRBS lasts :func:`prbs_length_s` and the sensor gives one output per
    120 / (rpm slots) s; the least squares needs at least one output row per fast-rate
    parameter (output-rate count x output/input period).  Default (``requested`` None):
    Table 5's :data:`ID_MARKOV_OUTPUT`, lowered for a short PRBS to the largest count
    with two rows per parameter.

    Parameters
    ----------
    requested : int or None
        The count asked for [-], or None for the default.
    prbs_order : int
        Inverse PRBS order [-].
    rpm : float
        Engine speed [rpm].
    slots : int
        Sensor slots = outputs per engine cycle [-].

    Returns
    -------
    (int, bool)

    Raises
    ------
    ValueError
        ``requested`` needs more output samples than the experiment gives.
    """
    out_s = 120.0 / (rpm * slots)
    rows = int(prbs_length_s(prbs_order) / out_s)
    ratio = max(1, int(round(out_s / SAMPLE_S)))
    if requested is None:
        if rows >= 2 * ID_MARKOV_OUTPUT * ratio:
            return ID_MARKOV_OUTPUT, False
        return max(2, rows // (2 * ratio)), True
    if requested * ratio > rows - 1:
        raise ValueError(
            f"n_markov_output = {requested}: the order-{prbs_order} PRBS at {rpm:g} rpm gives "
            f"about {rows} output samples, fewer than the {requested * ratio} Markov parameters "
            f"at 5 ms ({requested} x {ratio}); use at most {max(2, (rows - 1) // ratio)} or a "
            "higher PRBS order"
        )
    return int(requested), False


def identify_at(
    params: EVVTParams,
    rpm: float,
    *,
    plant: str = "mujoco",
    order: int = 4,
    n_markov_output: int | None = None,
    prbs_order: int = ID_ORDER,
    preset: str | None = None,
):
    """Run the Table 5 experiment at ``rpm`` [rpm] on ``params`` and identify G (eq. (44)).

    Parameters
    ----------
    params : EVVTParams
    rpm : float
        Engine speed [rpm]; see :func:`check_rpm`.
    plant : {'mujoco', 'analytic'}
    order : int
        Model order of H and G [-] (Table 5: 4).
    n_markov_output : int, optional
        Markov parameters at the output rate; see :func:`markov_output_count`.
    prbs_order : int
        Inverse PRBS order [-] (Table 5: 13).
    preset : str, optional
        Name recorded in the settings.

    Returns
    -------
    (Identified, dict)
        The identification and its settings (units in the keys: ``*_s`` seconds,
        ``*_deg`` crank degrees, ``kp`` bench unit per crank deg).
    """
    check_rpm(rpm)
    nmo, lowered = markov_output_count(n_markov_output, prbs_order, rpm, params.sensor.slots)
    exp = run_experiment(params, rpm, order=prbs_order, plant=plant)
    ident = identify_experiment(exp, order=order, n_markov_output=nmo)
    settings = {
        "preset": preset,
        "plant": plant,
        "rpm": rpm,
        "order": order,
        "markov_output": nmo,
        "markov_default_lowered": lowered,
        "n_markov_fast": ident.n_markov,
        "prbs_order": prbs_order,
        "prbs_length_s": prbs_length_s(prbs_order),
        "kp": exp.kp,
        "unit_deg_s": exp.unit_deg_s,
        "amplitude_deg": ID_AMPLITUDE_DEG,
        "centre_deg": ID_CENTRE_DEG,
        "input_sample_s": SAMPLE_S,
        "output_sample_s": exp.output_sample_s,
        "n_outputs": int(len(exp.y)),
    }
    return ident, settings


def run_experiment(
    params: EVVTParams,
    rpm: float,
    kp: float = ID_KP,
    unit_deg_s: float | None = None,
    order: int = ID_ORDER,
    amplitude_deg: float = ID_AMPLITUDE_DEG,
    centre_deg: float = ID_CENTRE_DEG,
    plant: str = "mujoco",
) -> Experiment:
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
    check_rpm(rpm)
    t0 = ref.start_crank_deg / crank_rate_deg_s(rpm)
    n = len(ref.values)
    # the sensor's slots pass half a control period after the control instants (at the
    # held phase): events exactly on the 5 ms grid would fall on either side of a control
    # update as the phase moves, and the sampled loop would change from event to event
    w = crank_rate_deg_s(rpm)
    offset = (0.5 * SAMPLE_S * w) % params.sensor.pitch_deg
    params = params.replace(sensor__offset_deg=offset)
    run = run_closed_loop(
        bench_p(kp=kp, unit_deg_s=unit),
        ref,
        params,
        rpm=rpm,
        plant=plant,
        duration_s=t0 + n * SAMPLE_S,
        initial_phase_deg=centre_deg,
    )
    u = np.asarray(ref.values, dtype=float)
    ev = run.events
    m = (ev[:, 0] > t0) & (ev[:, 0] <= t0 + n * SAMPLE_S)
    te, meas = ev[m, 0], ev[m, 2]
    idx = np.minimum(np.floor((te - t0) / SAMPLE_S + 1e-9).astype(int), n - 1)
    y = meas - np.mean(meas)
    return Experiment(
        float(rpm), u - np.mean(u), y, idx, float(np.mean(np.diff(te))), kp, unit, params, run
    )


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
    X = solve_sylvester(T[:k, :k], -T[k:, k:], -T[:k, k:])  # As X - X Af + A12 = 0
    Bt, Ct = Z.T @ B, C @ Z
    Bs = Bt[:k] - X @ Bt[k:]
    return ct.ss(T[:k, :k], Bs, Ct[:, :k], np.zeros((1, 1))), fast, d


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


def identify_experiment(
    exp: Experiment, order: int = 4, n_markov_output: int | None = None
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
    fit = identify(exp.u, exp.y, SAMPLE_S, n_markov=n_markov, y_index=exp.y_index, n_states=order)
    G = indirect_closed_loop(fit.sys, exp.kp, order=order)
    return Identified(
        fit.sys,
        G,
        d2c_tustin(G),
        order,
        auto.order,
        np.asarray(auto.singular_values),
        n_markov,
        float(fit.residual_ratio),
        exp,
    )
