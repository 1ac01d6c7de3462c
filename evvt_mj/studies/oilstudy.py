# evvt_mj.studies.oilstudy: the oil viscosity study of Sec. 7.4 on the bench preset.
"""Oil viscosity and the speed of the phaser (Sec. 7.4).

The bench test: 1500 rpm, 25 C, the OCC (59), a 20 crank-deg advance step; 10-90 %
rise time 0.30 s with SAE 5W-20 and 0.48 s with SAE 30.  Here oil grade and
temperature enter the model only through the viscosity (ASTM D341, ``evvt_mj.physics.oil``)
and the Petroff films of the gear set; the motor's voltage limit caps its speed.

* :func:`step_test` runs one step and measures it (rise time, the motor-minus-ring
  speed while the drive is at its voltage limit).
* :func:`calibrate` fits the oil drag multiplier and the voltage limit to the two rise
  times (the bench preset's :data:`evvt_mj.params.presets.BENCH_DRAG_SCALE` and
  :data:`~evvt_mj.params.presets.BENCH_VOLTAGE_LIMIT` come from it).
* :func:`temperature_sweep` predicts, without re-calibrating, the rise time against
  oil temperature for several grades.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..analysis.response import rise_time
from ..params.groups import EVVTParams
from ..params.presets import bench
from ..sim.closedloop import run_closed_loop
from ..sim.references import CYCLE_DEG, Step, crank_rate_deg_s
from .benchdata import RISE_TIMES_S

__all__ = [
    "StepResult",
    "rise_time",
    "step_test",
    "calibrate",
    "hold_voltage",
    "temperature_sweep",
    "SWEEP_GRADES",
    "SWEEP_TEMPERATURES_C",
]

#: Grades and temperatures [deg C] of the prediction (Sec. 7.4's oil dependence).
SWEEP_GRADES = ("0W-20", "5W-20", "5W-30", "SAE 30")
SWEEP_TEMPERATURES_C = tuple(float(t) for t in range(-10, 111, 10))


@dataclass
class StepResult:
    """One step test.

    Attributes
    ----------
    rise_s : float
        10-90 % rise time [s] of the measured phase (the 4-slot sensor's samples,
        interpolated linearly); NaN if the step does not reach 90 %.
    saturation_speed_rad_s : float
        Peak of the carrier (motor) minus ring speed [rad/s] averaged over one engine
        cycle (the cam torque ripple removed) after the step: the speed the motor
        reaches, capped by its voltage limit when that limit is active.
    saturation_speed_rpm : float
        The same in rpm.
    saturated_fraction : float
        Fraction of the samples of the rise (10 % to 90 %) at which the drive is at its
        voltage limit [-] (with the cam ripple, the limit is hit at the torque peaks).
    final_deg : float
        Phase at the end of the run [crank deg].
    run : evvt_mj.sim.closedloop.ClosedLoopRun
    """

    rise_s: float
    saturation_speed_rad_s: float
    saturation_speed_rpm: float
    saturated_fraction: float
    final_deg: float
    run: object = field(repr=False)

    def to_dict(self) -> dict:
        return {
            "rise_s": self.rise_s,
            "saturation_speed_rad_s": self.saturation_speed_rad_s,
            "saturation_speed_rpm": self.saturation_speed_rpm,
            "saturated_fraction": self.saturated_fraction,
            "final_deg": self.final_deg,
        }


def step_test(
    params: EVVTParams | None = None,
    rpm: float = 1500.0,
    controller=None,
    initial_deg: float = 10.0,
    amplitude_deg: float = 20.0,
    duration_s: float = 1.5,
    plant: str = "mujoco",
) -> StepResult:
    """A phase step on a plant and its measurements (Sec. 7.4, Fig. 15).

    Parameters
    ----------
    params : EVVTParams, optional
        Default the bench preset.
    rpm : float
        Engine speed [rpm].
    controller : controllers.Controller, optional
        Default the bench OCC (59) with ring-speed feedforward.
    initial_deg, amplitude_deg : float
        Held phase before the step and the step [crank deg] (advance positive).  The
        step is applied one engine cycle after the start.
    duration_s : float
        Run length [s].
    plant : {'mujoco', 'analytic'}
        The analytic plant has no voltage limit.
    """
    from controllers import bench_occ

    p = bench() if params is None else params
    ctl = bench_occ() if controller is None else controller
    ref = Step(initial_deg=initial_deg, start_cycle=1.0, amplitude_deg=amplitude_deg)
    run = run_closed_loop(
        ctl, ref, p, rpm=rpm, plant=plant, duration_s=duration_s, initial_phase_deg=initial_deg
    )
    tr = run.trajectory
    t0 = CYCLE_DEG / crank_rate_deg_s(rpm)
    # measured as on the bench, from the cam sensor's samples: they are taken at fixed
    # camshaft angles, so the cam torque ripple of the phase does not enter (the true
    # phase's ripple would move the 90 % crossing on the slow final approach)
    ev = run.events
    rise = rise_time(ev[:, 0], ev[:, 2], initial_deg, initial_deg + amplitude_deg, t0)
    d = tr.carrier_speed_rad_s - tr.ring_speed_rad_s
    v = np.abs(tr.motor_voltage_v)
    from ..sim.simulator import rpm_to_ring_speed

    vmax = p.motor.drive_voltage_limit(rpm_to_ring_speed(rpm))
    at_limit = (tr.t_s >= t0) & (v >= vmax * (1 - 1e-4))
    dt = float(tr.t_s[1] - tr.t_s[0])
    win = max(1, int(round(t0 / dt)))
    dm = np.convolve(d, np.ones(win) / win, mode="valid")  # one-cycle running mean
    tm = tr.t_s[win - 1 :]
    sat = float(np.max(dm[tm >= t0 + t0])) if np.any(tm >= 2 * t0) else math.nan
    y = (tr.phase_deg - initial_deg) / amplitude_deg
    during = (tr.t_s >= t0) & (y >= 0.1) & (y <= 0.9)
    frac = float(np.mean(at_limit[during])) if during.any() else math.nan
    return StepResult(rise, sat, sat * 30.0 / math.pi, frac, float(tr.phase_deg[-1]), run)


def _with_oil(p: EVVTParams, grade: str, temperature_c: float = 25.0, **kw) -> EVVTParams:
    return p.replace(oil__grade=grade, oil__temperature_c=temperature_c, **kw)


def calibrate(
    base: EVVTParams | None = None,
    targets: dict | None = None,
    drag_bracket=(1.0, 200.0),
    voltage_bracket=None,
    tol_s: float = 0.002,
    max_iter: int = 30,
    unit_deg_s: float | None = None,
    progress=None,
) -> dict:
    """Fit the oil drag multiplier and the voltage limit to the Sec. 7.4 rise times.

    For a drag multiplier, the voltage limit is found by bisection so that the first
    grade's step rises in its target time (less voltage, slower); the drag multiplier
    is then found by bisection so that the second grade's rises in its target (more
    drag, slower).  MuJoCo plant, 1500 rpm, 25 C, OCC (59).

    Parameters
    ----------
    base : EVVTParams, optional
        Default the bench preset (its drag and limit are replaced).
    targets : dict, optional
        Grade -> rise time [s]; default :data:`RISE_TIMES_S` (two grades, the less
        viscous first).
    drag_bracket : (float, float)
        Search interval of ``oil.drag_scale`` [-].
    voltage_bracket : (float, float), optional
        Search interval of ``motor.voltage_limit`` [V] (the limit at 1500 rpm); default
        from the hold voltage to 1.05 times it.
    tol_s : float
        Rise-time tolerance [s].
    unit_deg_s : float, optional
        Bench command unit [deg/s] of the OCC (59); default
        ``controllers.units.DEG_S_PER_BENCH_UNIT``.
    progress : callable, optional
        Called with a one-line string after every evaluation.

    Returns
    -------
    dict
        ``drag_scale``, ``voltage_limit`` [V, at 1500 rpm], ``hold_voltage`` [V], ``rise_s`` per
        grade, ``evaluations``.

    Raises
    ------
    ValueError
        If the first target cannot be met anywhere in the brackets (the message names
        them).  If the second cannot, the closest drag of the bracket is returned and
        its rise time shows it.
    """
    p0 = bench() if base is None else base
    targets = dict(RISE_TIMES_S if targets is None else targets)
    if len(targets) != 2:
        raise ValueError(f"targets = {targets!r}: must give exactly two grades")
    (g1, t1), (g2, t2) = targets.items()
    count = [0]

    from controllers import DEG_S_PER_BENCH_UNIT, bench_occ

    unit = DEG_S_PER_BENCH_UNIT if unit_deg_s is None else float(unit_deg_s)

    def rise(p, grade):
        count[0] += 1
        r = step_test(_with_oil(p, grade), controller=bench_occ(unit_deg_s=unit)).rise_s
        if progress:
            progress(
                f"  drag {p.oil.drag_scale:.4g}, limit {p.motor.voltage_limit:.6g} V, "
                f"{grade}: rise {r:.4f} s"
            )
        return r

    hold = hold_voltage(p0)
    vb = (hold, 1.05 * hold) if voltage_bracket is None else tuple(voltage_bracket)

    def voltage_for(drag):
        lo, hi = vb  # lo: too slow (or stalls), hi: too fast
        p = p0.replace(oil__drag_scale=drag)
        r_hi = rise(p.replace(motor__voltage_limit=hi), g1)
        if not r_hi <= t1:
            return None  # too much drag: slower than the target unlimited
        for _ in range(max_iter):
            mid = 0.5 * (lo + hi)
            r = rise(p.replace(motor__voltage_limit=mid), g1)
            if abs(r - t1) <= tol_s:
                return mid
            if math.isnan(r) or r > t1:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    lo, hi = drag_bracket
    result = None
    for _ in range(max_iter):
        mid = math.sqrt(lo * hi)
        v = voltage_for(mid)
        if v is None:
            hi = mid
            continue
        r2 = rise(p0.replace(oil__drag_scale=mid, motor__voltage_limit=v), g2)
        result = (mid, v, r2)
        if abs(r2 - t2) <= tol_s:
            break
        if math.isnan(r2) or r2 > t2:
            hi = mid
        else:
            lo = mid
    if result is None:
        raise ValueError(
            f"calibrate: drag_bracket = {drag_bracket!r}: the {g1} step is slower "
            f"than {t1} s at every drag in it, even with voltage_bracket = {vb!r}"
        )
    drag, v, r2 = result
    r1 = rise(p0.replace(oil__drag_scale=drag, motor__voltage_limit=v), g1)
    return {
        "drag_scale": drag,
        "voltage_limit": v,
        "hold_voltage": hold,
        "rise_s": {g1: r1, g2: r2},
        "evaluations": count[0],
    }


def hold_voltage(p: EVVTParams, rpm: float = 1500.0) -> float:
    """Drive voltage [V] that holds the phase at ``rpm`` against the mean cam torque
    (:func:`evvt_mj.physics.governor.hold_voltage` at the ring's speed)."""
    from ..physics import governor
    from ..sim.simulator import rpm_to_ring_speed

    load = p.cam.friction_torque if p.cam.enabled else 0.0
    return governor.hold_voltage(p, rpm_to_ring_speed(rpm), load)


def temperature_sweep(
    params: EVVTParams | None = None,
    grades=SWEEP_GRADES,
    temperatures_c=SWEEP_TEMPERATURES_C,
    rpm: float = 1500.0,
    duration_s: float = 3.0,
    progress=None,
) -> dict:
    """Rise time of the Sec. 7.4 step against oil temperature, per grade (no re-fit).

    Returns
    -------
    dict
        ``temperatures_c`` and, per grade, a list of results (``rise_s``,
        ``saturation_speed_rpm``, ``viscosity_mpa_s``) in temperature order.
    """
    from ..physics.oil import dynamic_viscosity

    p0 = bench() if params is None else params
    out = {"temperatures_c": [float(t) for t in temperatures_c], "grades": {}}
    for g in grades:
        rows = []
        for tc in temperatures_c:
            r = step_test(_with_oil(p0, g, float(tc)), rpm=rpm, duration_s=duration_s)
            rows.append(
                {
                    "rise_s": r.rise_s,
                    "saturation_speed_rpm": r.saturation_speed_rpm,
                    "viscosity_mpa_s": float(dynamic_viscosity(g, float(tc))) * 1e3,
                }
            )
            if progress:
                progress(f"  {g} at {tc:g} C: rise {r.rise_s:.3f} s")
        out["grades"][g] = rows
    return out
