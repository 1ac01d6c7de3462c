"""Timestep convergence over the operating envelope: does halving dt move the phase?

For every point (preset x oil temperature x engine speed x loop) the phase after
``--duration`` seconds (default 1 s) is simulated at dt and dt/2; a point passes when
the two differ by at most ``--tol`` crank deg (default 0.01, the envelope's bar; the
timestep-convergence row of `evvt validate` holds its one point to 5e-3).  Cam load on,
oil SAE 5W-20.

* open loop: carrier command = ring speed (a constant), phase held from 20 crank deg
  (mid-range, clear of the end stops); the governor (35) alone carries the cam torque.
* closed loop: the preset's own controller (``occ`` on paper(), ``occ-bench`` on
  bench(), controllers/presets.py) holding a reference of 20 crank deg through the
  cam sensor.

A point whose phase at dt leaves 20 +- ``--hold-band`` deg (or reaches an end stop) is
marked "no hold": the preset cannot hold the phase there at all, whatever the step; the
table says so instead of hiding it (its dt-difference is still printed, not judged).

Both presets take the oil on top of their motor (the paper preset solves its motor at
the reference oil, 5W-20 at 25 C, and applies oil overrides after the solve).

Usage: python scripts/timestep_envelope.py [--dt 1e-4] [--duration 1] [--jobs 2]
       [--presets paper,bench] [--temps -20,25,110] [--rpms 600,...] [--loops open,closed]
Runs the grid in ``--jobs`` processes, one BLAS thread each.  Exit status 1 if any point
that holds fails the bar.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads

import argparse
import multiprocessing as mp
import sys
import time

RPMS = (600.0, 1000.0, 1480.0, 1500.0, 2000.0, 3000.0, 4500.0, 6000.0)
TEMPS = (-20.0, 25.0, 110.0)
PHASE0 = 20.0
CONTROLLER = {"paper": "occ", "bench": "occ-bench"}


def params_for(preset, temp, dt):
    from evvt_mj.params.presets import PRESETS

    return PRESETS[preset]().replace(
        oil__grade="5W-20", oil__temperature_c=temp, solver__timestep=dt
    )


def phase_after(preset, temp, rpm, loop, dt, duration):
    """(phase after ``duration`` [crank deg], min phase, max phase, max |V| / limit)."""
    import numpy as np

    p = params_for(preset, temp, dt)
    if loop == "open":
        from evvt_mj.sim.simulator import Simulator

        sim = Simulator(p)
        sim.reset(phase_deg=PHASE0, rpm=rpm)
        tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s(), period_s=5e-3)
    else:
        from controllers import make
        from evvt_mj.sim.closedloop import run_closed_loop
        from evvt_mj.sim.references import Reference

        run = run_closed_loop(
            make(CONTROLLER[preset]),
            Reference(initial_deg=PHASE0),
            params=p,
            rpm=rpm,
            duration_s=duration,
        )
        tr = run.trajectory
    ph = np.asarray(tr.phase_deg)
    ph = ph[np.isfinite(ph)]
    v = np.asarray(tr.motor_voltage_v)
    v = v[np.isfinite(v)]
    return (
        float(ph[-1]),
        float(ph.min()),
        float(ph.max()),
        float(np.max(np.abs(v))) / p.motor.drive_voltage_limit(rpm * np.pi / 60.0),
    )


def point(args):
    preset, temp, rpm, loop, dt, duration = args
    t0 = time.perf_counter()
    a = phase_after(preset, temp, rpm, loop, dt, duration)
    b = phase_after(preset, temp, rpm, loop, dt / 2, duration)
    return args, a, b, time.perf_counter() - t0


def main(argv=None):
    from evvt_mj.params.groups import SolverParams

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dt", type=float, default=SolverParams().timestep)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--tol", type=float, default=0.01)
    ap.add_argument("--hold-band", type=float, default=10.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--presets", default="paper,bench")
    ap.add_argument("--temps", default=",".join(f"{t:g}" for t in TEMPS))
    ap.add_argument("--rpms", default=",".join(f"{r:g}" for r in RPMS))
    ap.add_argument("--loops", default="open,closed")
    a = ap.parse_args(argv)
    grid = [
        (pr, float(t), float(r), lp, a.dt, a.duration)
        for pr in a.presets.split(",")
        for lp in a.loops.split(",")
        for t in a.temps.split(",")
        for r in a.rpms.split(",")
    ]
    t0 = time.perf_counter()
    if a.jobs > 1:
        with mp.get_context("spawn").Pool(a.jobs) as pool:
            res = pool.map(point, grid, chunksize=1)
    else:
        res = [point(g) for g in grid]
    from evvt_mj.params.groups import GearParams

    stop = GearParams().phasing_range_deg
    print(
        f"dt = {a.dt:g} s vs dt/2, {a.duration:g} s, cam load on, 5W-20, phase from "
        f"{PHASE0:g} crank deg; bar |difference| <= {a.tol:g} crank deg"
    )
    hdr = (
        f"{'preset':6} {'loop':6} {'oil C':>5} {'rpm':>5} {'phase@dt':>10} {'phase@dt/2':>10} "
        f"{'diff':>9} {'|V|/lim':>7}  verdict"
    )
    print(hdr)
    print("-" * len(hdr))
    bad = nohold = 0
    for (pr, t, r, lp, _, _), (pa, lo, hi, vr), (pb, *_), _s in res:
        diff = abs(pa - pb)
        holds = lo > 0.05 and hi < stop - 0.05 and abs(pa - PHASE0) <= a.hold_band
        if not holds:
            verdict = "no hold"
            nohold += 1
        elif diff <= a.tol:
            verdict = "pass"
        else:
            verdict = "FAIL"
            bad += 1
        print(
            f"{pr:6} {lp:6} {t:5g} {r:5.0f} {pa:10.4f} {pb:10.4f} {diff:9.2e} {vr:7.3f}  {verdict}"
        )
    print(
        f"{len(res)} points: {len(res) - bad - nohold} pass, {bad} fail, {nohold} no hold; "
        f"{time.perf_counter() - t0:.0f} s wall with {a.jobs} processes"
    )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
