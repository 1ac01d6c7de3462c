# evvt_mj.studies.benchstudy: the bench experiments of Sec. 7 on the bench preset.
"""The bench experiments (Sec. 7.2-7.3, Figs. 11-13, Table 6), run on the bench preset.

Controllers, each with the engine-speed feedforward (55):

* ``"P"``: the proportional law (60), 0.08 bench units per crank deg;
* ``"OCC"``: the paper's OCC (59);
* ``"OCC-ID"``: an OCC designed here (``controllers.occ``) from the model identified on
  the bench preset (``evvt_mj.ident.experiment``), with the weights (58) and the output
  bound that makes (56) give (59).

Table 6 is measured from simulated sinusoid responses (:func:`sine_response`): the
reference is 10 crank deg about 20 deg at each frequency; after a settling time the
measured phase (the 4-slot sensor's samples) and the reference are fitted with a
sinusoid of that frequency over whole periods; magnitude = amplitude ratio, lag = phase
difference [deg], taken on the branch continuous from 0 at low frequency.

Every run is a task ``(kind, kwargs)`` executed by :func:`run_task`, so a report can
spread them over processes (:func:`run_tasks`).
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from ..analysis.response import fit_sinusoid
from ..params.presets import PRESETS
from ..sim.closedloop import run_closed_loop
from ..sim.references import CYCLE_DEG, Sine, Square, bench_transition, crank_rate_deg_s
from .benchdata import TABLE6_HZ

__all__ = [
    "CONTROLLERS",
    "AMPLITUDE_DEG",
    "CENTRE_DEG",
    "make_controller",
    "sine_response",
    "fit_sinusoid",
    "run_task",
    "run_tasks",
    "table6_tasks",
    "unwrap_lags",
]

#: Controller names of the bench study.
CONTROLLERS = ("P", "OCC", "OCC-ID")
#: Sec. 7.3: sinusoids of 10 crank deg about 20 deg from the most retarded stop.
AMPLITUDE_DEG = 10.0
CENTRE_DEG = 20.0


def make_controller(name: str, num=None, den=None):
    """A bench controller by name (``num``/``den``: K(s) of "OCC-ID")."""
    from controllers import bench_occ, bench_p

    if name == "P":
        return bench_p()
    if name == "OCC":
        return bench_occ()
    if name == "OCC-ID":
        if num is None or den is None:
            raise ValueError("controller 'OCC-ID': needs num and den of the designed K(s)")
        return bench_occ(num=num, den=den)
    raise ValueError(f"controller = {name!r}: must be one of {CONTROLLERS}")


def _periods(freq_hz: float) -> float:
    """Periods fitted per frequency: half a period below 0.05 Hz (0.01 Hz: 50 s, enough
    for the three-parameter fit of a settled linear response), one up to 0.1 Hz, two up
    to 0.4 Hz, then four."""
    if freq_hz < 0.05:
        return 0.5
    return 1 if freq_hz <= 0.1 else (2 if freq_hz <= 0.4 else 4)


def sine_response(
    controller: str,
    rpm: float,
    freq_hz: float,
    preset: str = "bench",
    num=None,
    den=None,
    settle_s: float = 3.0,
    periods: int | None = None,
    keep_trace: bool = False,
    plant: str = "mujoco",
    params=None,
    with_health: bool = False,
) -> dict:
    """Closed-loop response to a 10 deg sinusoid about 20 deg (Sec. 7.3, Table 6).

    Returns
    -------
    dict
        ``mag`` [-], ``lag_deg`` (in (-90, 270]; see :func:`unwrap_lags` for the branch
        across frequencies), ``offset_deg`` (mean measured minus centre), the settings,
        and with ``keep_trace`` the time, reference and measured phase of the last
        period (for Fig. 13); with ``with_health`` the run's ``health`` summary.
        ``params``: the parameters to run instead of the preset's (``preset`` then only
        names them in the result).
    """
    n = _periods(freq_hz) if periods is None else float(periods)
    p = PRESETS[preset]() if params is None else params
    ref = Sine(
        initial_deg=CENTRE_DEG, start_cycle=1.0, amplitude_deg=AMPLITUDE_DEG, frequency_hz=freq_hz
    )
    t0 = CYCLE_DEG / crank_rate_deg_s(rpm)
    dur = t0 + settle_s + n / freq_hz
    run = run_closed_loop(
        make_controller(controller, num, den),
        ref,
        p,
        rpm=rpm,
        plant=plant,
        duration_s=dur,
        initial_phase_deg=CENTRE_DEG,
    )
    ev = run.events
    m = ev[:, 0] >= dur - n / freq_hz - 1e-12
    te, meas = ev[m, 0], ev[m, 2]
    amp, ph, c = fit_sinusoid(te - t0, meas, freq_hz)
    lag = (-math.degrees(ph)) % 360.0
    if lag > 270.0:
        lag -= 360.0
    out = {
        "controller": controller,
        "rpm": float(rpm),
        "freq_hz": float(freq_hz),
        "preset": preset,
        "mag": amp / AMPLITUDE_DEG,
        "lag_deg": lag,
        "offset_deg": c - CENTRE_DEG,
        "periods": n,
        "settle_s": settle_s,
        "samples": int(m.sum()),
    }
    if with_health:
        out["health"] = run.health
    if keep_trace:
        tr = run.trajectory
        k = tr.t_s >= dur - min(n, 1.0) / freq_hz - 1e-12
        out["trace"] = {
            "t_s": tr.t_s[k].tolist(),
            "reference_deg": tr.reference_deg[k].tolist(),
            "phase_deg": tr.phase_deg[k].tolist(),
            "measured_deg": tr.measured_deg[k].tolist(),
        }
    return out


def unwrap_lags(lags_deg) -> np.ndarray:
    """Lags across increasing frequencies on the branch continuous from the first."""
    out = np.array(lags_deg, dtype=float)
    for i in range(1, len(out)):
        out[i] += 360.0 * np.round((out[i - 1] - out[i]) / 360.0)
    return out


def _trajectory(controller, rpm, kind, preset="bench", num=None, den=None, plant="mujoco"):
    """Fig. 11 (step responses: a 0.5 Hz square wave of 10 deg about 20 deg) and Fig. 12
    (a 20 deg advance in three cycles, 10, 6.67 and 3.33 deg, then held) traces."""
    p = PRESETS[preset]()
    if kind == "square":
        ref = Square(
            initial_deg=CENTRE_DEG,
            start_cycle=1.0,
            amplitude_deg=AMPLITUDE_DEG,
            period_cycles=None,
            frequency_hz=0.5,
        )
        dur = CYCLE_DEG / crank_rate_deg_s(rpm) + 4.0
    elif kind == "trajectory":
        ref = bench_transition(initial_deg=10.0, change_deg=20.0)
        dur = CYCLE_DEG / crank_rate_deg_s(rpm) * 4 + 0.6
    else:
        raise ValueError(f"kind = {kind!r}: must be 'square' or 'trajectory'")
    run = run_closed_loop(
        make_controller(controller, num, den), ref, p, rpm=rpm, plant=plant, duration_s=dur
    )
    tr = run.trajectory
    err = tr.phase_deg - tr.reference_deg
    return {
        "controller": controller,
        "rpm": float(rpm),
        "kind": kind,
        "t_s": tr.t_s.tolist(),
        "reference_deg": tr.reference_deg.tolist(),
        "phase_deg": tr.phase_deg.tolist(),
        "measured_deg": tr.measured_deg.tolist(),
        "rms_error_deg": float(np.sqrt(np.nanmean(err**2))),
        "cycle_end_error_deg": run.cycle_end_error_deg.tolist(),
    }


def _identify(preset, rpm, prbs_order=13, markov_output=(100,), plant="mujoco"):
    """The Table 5 experiment and its identification (several Markov counts)."""
    from ..ident.experiment import describe_tf, identify_experiment, run_experiment

    exp = run_experiment(PRESETS[preset](), rpm, order=prbs_order, plant=plant)
    out = {
        "preset": preset,
        "rpm": float(rpm),
        "prbs_order": prbs_order,
        "duration_s": exp.duration_s,
        "output_sample_s": exp.output_sample_s,
        "output_samples": int(len(exp.y)),
        "fits": [],
    }
    for nmo in markov_output:
        r = identify_experiment(exp, order=4, n_markov_output=nmo)
        out["fits"].append(
            {
                "markov_output": nmo,
                "n_markov": r.n_markov,
                "auto_order": r.auto_order,
                "residual_ratio": r.residual_ratio,
                "singular_values": (r.singular_values[:12] / r.singular_values[0]).tolist(),
                "plant": describe_tf(r.plant),
                "closed_loop_poles_z": [
                    [z.real, z.imag] for z in np.linalg.eigvals(r.closed_loop.A)
                ],
            }
        )
    return out


def _step(preset, grade, temperature_c, duration_s=1.5):
    from .oilstudy import step_test

    p = PRESETS[preset](oil__grade=grade, oil__temperature_c=temperature_c)
    r = step_test(p, duration_s=duration_s)
    out = {"grade": grade, "temperature_c": float(temperature_c), **r.to_dict()}
    tr = r.run.trajectory
    out["trace"] = {
        "t_s": tr.t_s.tolist(),
        "phase_deg": tr.phase_deg.tolist(),
        "speed_diff_rad_s": (tr.carrier_speed_rad_s - tr.ring_speed_rad_s).tolist(),
        "voltage_v": tr.motor_voltage_v.tolist(),
    }
    return out


_KINDS = {"sine": sine_response, "trajectory": _trajectory, "identify": _identify, "step": _step}


def run_task(task):
    """Run one ``(kind, kwargs)`` task; returns (task, result, seconds)."""
    kind, kw = task
    t = time.perf_counter()
    res = _KINDS[kind](**kw)
    return task, res, time.perf_counter() - t


def run_tasks(tasks, workers: int | None = None, log=None) -> list:
    """Run tasks, in ``workers`` processes (default: the CPU count, at most 2),
    longest first; returns the results in the order of ``tasks``."""
    workers = min(2, os.cpu_count() or 1) if workers is None else int(workers)
    order = sorted(range(len(tasks)), key=lambda i: -_cost(tasks[i]))
    results = [None] * len(tasks)
    done = 0
    t0 = time.perf_counter()

    def note(i, res, sec):
        nonlocal done
        results[i] = res
        done += 1
        if log:
            kind, kw = tasks[i]
            what = ", ".join(f"{k}={v}" for k, v in kw.items() if k not in ("num", "den"))
            log(
                f"  [{done}/{len(tasks)}] {kind} {what}: {sec:.1f} s "
                f"(elapsed {time.perf_counter() - t0:.0f} s)"
            )

    if workers <= 1:
        for i in order:
            _, res, sec = run_task(tasks[i])
            note(i, res, sec)
        return results
    with ProcessPoolExecutor(max_workers=workers) as ex:
        futs = {ex.submit(run_task, tasks[i]): i for i in order}
        from concurrent.futures import as_completed

        for f in as_completed(futs):
            _, res, sec = f.result()
            note(futs[f], res, sec)
    return results


def _cost(task) -> float:
    """Rough simulated seconds of a task (for scheduling)."""
    kind, kw = task
    if kind == "sine":
        f = kw["freq_hz"]
        return kw.get("settle_s", 3.0) + _periods(f) / f
    if kind == "identify":
        return 82.0 * (2 ** (kw.get("prbs_order", 13) - 13))
    if kind == "step":
        return kw.get("duration_s", 1.5)
    return 4.0


def table6_tasks(controllers=("P", "OCC"), rpms=(1000, 1500), occ_id=None, keep=(0.2, 1.0)):
    """Sinusoid tasks of Table 6; ``occ_id`` maps rpm -> (num, den) for "OCC-ID"."""
    tasks = []
    for rpm in rpms:
        for c in controllers:
            for f in TABLE6_HZ:
                kw = {"controller": c, "rpm": rpm, "freq_hz": f, "keep_trace": f in keep}
                if c == "OCC-ID":
                    kw["num"], kw["den"] = occ_id[rpm]
                tasks.append(("sine", kw))
    return tasks
