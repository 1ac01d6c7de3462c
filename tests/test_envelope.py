"""Presets that hold over their stated envelope (evvt_mj.params.presets.ENVELOPES): with the cam
load on and each preset's own controller, a phase held at 20 crank deg stays within 1 deg
for 2 s at every grid point inside; and the bench preset's known conflict below it."""

import numpy as np
import pytest

import controllers
from evvt_mj import bench, paper, run_closed_loop
from evvt_mj.params.presets import ENVELOPES, in_envelope
from evvt_mj.sim.references import Step

PRESET = {"paper": (paper, "occ"), "bench": (bench, "occ-bench")}
RPMS = (600.0, 1000.0, 1480.0, 1500.0, 2000.0, 3000.0, 4500.0, 6000.0)
TEMPS = (-20.0, 25.0, 110.0)
HOLD = Step(initial_deg=20.0, amplitude_deg=0.0, start_cycle=1e6)  # no step: a hold


def held_deviation(preset, rpm, temp):
    make, ctl = PRESET[preset]
    run = run_closed_loop(
        controllers.make(ctl),
        HOLD,
        make(oil__temperature_c=temp),
        rpm=rpm,
        duration_s=2.0,
        initial_phase_deg=20.0,
    )
    return float(np.max(np.abs(run.trajectory.phase_deg - 20.0))), run


def _inside():
    """The grid points inside each envelope; those off the paper's 1500 rpm are slow (a
    2 s run each: the fast tier keeps 1500 rpm at every temperature)."""
    pts = []
    for preset in PRESET:
        for rpm in RPMS:
            temps = TEMPS if rpm in (600.0, 1500.0, 2000.0, 6000.0) else (25.0,)
            pts += [
                (preset, rpm, t)
                if rpm == 1500.0
                else pytest.param(preset, rpm, t, marks=pytest.mark.slow)
                for t in temps
                if in_envelope(preset, rpm, t)
            ]
    return pts


@pytest.mark.parametrize("preset, rpm, temp", _inside())
def test_preset_holds_a_phase_inside_its_envelope(preset, rpm, temp):
    dev, run = held_deviation(preset, rpm, temp)
    assert dev <= 1.0, f"{preset} at {rpm:g} rpm, {temp:g} C: {dev:.3f} crank deg"
    assert run.health["at_voltage_limit_share"] <= 0.2


def test_envelope_covers_the_speeds_the_issue_asks_for():
    """The paper preset holds 600-6000 rpm at -20..110 C; the bench preset 2000-6000 rpm,
    and 1500 rpm from 25 C, where its Sec. 7.4 calibration was made."""
    assert all(in_envelope("paper", r, t) for r in RPMS for t in TEMPS)
    assert all(in_envelope("bench", r, t) for r in (2000.0, 6000.0) for t in TEMPS)
    assert in_envelope("bench", 1500.0, 25.0) and not in_envelope("bench", 1000.0, 25.0)
    assert set(ENVELOPES) == set(PRESET)


@pytest.mark.parametrize("rpm, at_least", [(600.0, 5.0), (1000.0, 2.0)])
def test_bench_preset_below_its_envelope_the_conflict(rpm, at_least):
    """The bench preset's governor is integral-only (kp at the fit's lower bound: Table 6 and
    (56) want a soft speed loop), so nothing stiff holds the carrier against the cam torque
    ripple: at low engine speed the true phase swings by degrees.  The fit is kept (it is
    why the preset exists); this records the conflict, and fails when it goes away."""
    dev, run = held_deviation("bench", rpm, 25.0)
    assert dev > at_least
    meas = np.max(np.abs(run.trajectory.measured_deg - 20.0))
    assert meas < dev / 2  # the 4-slot sensor samples at fixed camshaft angles
