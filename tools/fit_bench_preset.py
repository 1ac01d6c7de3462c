#!/usr/bin/env python
"""Fit the bench preset (evvt_mj.params.presets.bench) to the paper's bench data; print the values.

Two stages, repeated until the values settle:

1. Linear (analytic plant, eq. (40)'s structure with the bench governor): the PI gains
   of the bench's speed governor and the command scale (deg/s (carrier speed) per bench unit)
   minimise the misfit to Table 6 (closed loops of (60) and (59), 1000 and 1500 rpm,
   magnitude in dB and lag / 10 deg) and to (56) (magnitude over 1-10 rad/s in dB,
   phase over 3-10 rad/s / 5 deg).  The sampled sensor and the 5 ms controller are
   approximated by a delay of half the sensor period plus half the control period.
   The motor is the paper preset's (solved with the default oil).
2. MuJoCo: the oil drag multiplier and the voltage limit are fitted so that the 20 deg
   advance step at 1500 rpm, 25 C, OCC (59) rises in 0.30 s (5W-20) and 0.48 s (SAE 30)
   (evvt_mj.studies.oilstudy.calibrate).

Run:  python tools/fit_bench_preset.py   (about two minutes; a maintainer tool, not an
example: the examples in scripts/ are short and run by tests)
Copy the printed values into evvt_mj/params/presets.py and controllers/units.py.
"""

from __future__ import annotations

import sys
import time

import control as ct
import numpy as np
from scipy.optimize import least_squares

from controllers.presets import BENCH_OCC_DEN, BENCH_OCC_NUM, BENCH_P_KP
from evvt_mj.params.presets import bench
from evvt_mj.physics import analytic
from evvt_mj.studies.benchdata import TABLE6_HZ, gevvt_56, table6_columns
from evvt_mj.studies.oilstudy import calibrate

W6 = 2 * np.pi * np.array(TABLE6_HZ)
W_MAG = np.logspace(0, 1, 15)
W_PHASE = np.logspace(np.log10(3.0), 1, 8)
LAWS = {"P": ct.tf([BENCH_P_KP], [1]), "OCC": ct.tf(list(BENCH_OCC_NUM), list(BENCH_OCC_DEN))}


def delay_s(rpm):
    """Half the 4-slot sensor period plus half the 5 ms control period [s]."""
    return 0.5 * (120.0 / rpm / 4) + 0.5 * 0.005


def misfit(x, base, detail=False):
    kp, ki, jr, scale = np.exp(x)
    p = base.replace(governor__kp=kp, governor__ki=ki, motor__rotor_inertia=jr)
    G = analytic.plant(p) * scale
    r, rows = [], []
    for rpm, law, mag, lag in table6_columns():
        T = ct.feedback(G * LAWS[law], 1)
        if np.any(np.real(T.poles()) >= 0):
            return np.full(8 * 8 + len(W_MAG) + len(W_PHASE), 1e3)
        v = T(1j * W6) * np.exp(-1j * W6 * delay_s(rpm))
        our_lag = np.degrees(-np.unwrap(np.angle(v)))
        r += list(20 * np.log10(np.abs(v) / mag)) + list((our_lag - lag) / 10.0)
        rows.append((rpm, law, np.abs(v), our_lag))
    g56 = gevvt_56()
    r += list(20 * np.log10(np.abs(G(1j * W_MAG)) / np.abs(g56(1j * W_MAG))))
    r += list(np.degrees(np.angle(G(1j * W_PHASE) / g56(1j * W_PHASE))) / 5.0)
    return rows if detail else np.array(r)


def fit_linear(base):
    best = None
    for kp0 in (0.003, 0.03):
        for ki0 in (0.3, 3.0):
            for j0 in (0.03, 0.3):
                res = least_squares(
                    misfit,
                    np.log([kp0, ki0, j0, 8.0]),
                    args=(base,),
                    bounds=(np.log([1e-5, 1e-4, 1e-3, 1.0]), np.log([10.0, 1e3, 10.0, 50.0])),
                )
            if best is None or res.cost < best.cost:
                best = res
    return np.exp(best.x), best.cost


def main():
    t0 = time.time()
    p = bench()
    for it in range(int(sys.argv[1]) if len(sys.argv) > 1 else 3):
        (kp, ki, jr, scale), cost = fit_linear(p)
        p = p.replace(
            governor__kp=float(kp), governor__ki=float(ki), motor__rotor_inertia=float(jr)
        )
        print(
            f"[{it}] linear: kp = {kp:.6g} V s/rad, ki = {ki:.6g} V/rad, rotor {jr:.6g} kg m^2, "
            f"scale = {scale:.5g} deg/s per unit (misfit {cost:.2f}; "
            f"drag {p.oil.drag_scale:.4g})",
            flush=True,
        )
        cal = calibrate(p, unit_deg_s=float(scale), progress=lambda s: print(s, flush=True))
        p = p.replace(oil__drag_scale=cal["drag_scale"], motor__voltage_limit=cal["voltage_limit"])
        print(
            f"[{it}] oil: drag_scale = {cal['drag_scale']:.6g}, voltage_limit = "
            f"{cal['voltage_limit']:.7g} V (hold {cal['hold_voltage']:.7g} V), rise "
            f"{cal['rise_s']}",
            flush=True,
        )
    print("\nBENCH_GOVERNOR_KP =", f"{kp:.6g}")
    print("BENCH_GOVERNOR_KI =", f"{ki:.6g}")
    print("BENCH_INERTIA =", f"{analytic.total_inertia(p):.6g}")
    print("BENCH_DRAG_SCALE =", f"{cal['drag_scale']:.6g}")
    print("BENCH_VOLTAGE_LIMIT =", f"{cal['voltage_limit']:.7g}")
    print("DEG_S_PER_BENCH_UNIT =", f"{scale:.5g}")
    for rpm, law, mag, lag in misfit(np.log([kp, ki, jr, scale]), p, detail=True):
        print(rpm, law, np.round(mag, 2), np.round(lag))
    print(f"({time.time() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
