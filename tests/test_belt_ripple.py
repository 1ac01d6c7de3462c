"""The cam ripple's mean load behind a belt (evvt_mj.physics.ripple.ripple_load):
why Table 6's loops fail behind a soft belt at 1500 rpm (scripts/belt_resonance.py)."""

import math

import numpy as np
import pytest

from evvt_mj.analysis.lti import frequency_response
from evvt_mj.params.presets import bench, paper
from evvt_mj.physics import ripple
from evvt_mj.physics.analytic import disturbance_loop
from evvt_mj.physics.camtorque import cam_torque_mean
from evvt_mj.sim.simulator import Simulator
from evvt_mj.studies.drivetrain import belt_params


def test_cam_harmonics_rebuild_fig5_and_are_multiples_of_the_firing_order():
    """T(x) = T_f + Re sum T_m exp(i m 2 pi x / 720) gives back the binned profile (the
    Nyquist bin left out: measured 3.5e-3 N m at a preload step); 4 cylinders: orders 4 k."""
    p = bench()
    m, c = ripple.cam_harmonics(p)
    n, w = 4096, 720.0 / 4096
    x = np.arange(n) * w
    rebuilt = p.cam.friction_torque + np.real(np.exp(1j * np.outer(2 * np.pi * x / 720, m)) @ c)
    assert np.max(np.abs(rebuilt - cam_torque_mean(x, w, p.cam))) < 0.035
    assert set(m % 4) == {0} and abs(c[0]) == pytest.approx(6.546, abs=1e-3)
    assert len(ripple.cam_harmonics(p.replace(cam__enabled=False))[0]) == 0


@pytest.mark.parametrize("preset", [bench, paper])
def test_rigid_sun_mobility_is_eq_20_through_the_governor(preset):
    """With the rigid drive the sun moves with the carrier (ring held): Y = k^2 / (J s + B
    + (K/R)(Kmotor + K)) = -k x the cam-torque -> carrier-speed loop of eqs. (18)-(20) with
    (35) (analytic.disturbance_loop); measured 3.8e-5 over 1-1e4 rad/s (the ring servo's
    finite stiffness)."""
    p = preset()
    w = np.logspace(0, 4, 200)
    want = -p.gears.k * frequency_response(disturbance_loop(p), w)
    assert np.max(np.abs(ripple.sun_mobility(p, w) / want - 1)) < 4e-4


def test_sun_mobility_is_passive_and_a_stiff_belt_is_the_rigid_drive():
    """Re Y >= 0 (the gear set only dissipates); behind a 1e7 N m/rad belt the mobility is
    the rigid drive's below 100 rad/s (measured 5.2e-5 bench, 5.5e-4 paper)."""
    w = np.logspace(0, 4, 200)
    for k in (None, 300.0, 3000.0):
        assert ripple.sun_mobility(belt_params(bench(), k), w).real.min() > 0
    lo = np.logspace(0, 2, 50)
    for p in (bench(), paper()):
        stiff = ripple.sun_mobility(belt_params(p, 1e7, zeta=0.0), lo)
        assert np.max(np.abs(stiff / ripple.sun_mobility(p, lo) - 1)) < 5e-3


def _mean_cam_load(p, rpm, settle_s=1.0, turns=2):
    """MuJoCo: the governor holding speed (no outer loop) from 20 crank deg; the time mean
    of the applied cam torque minus T_f over ``turns`` camshaft turns after ``settle_s``."""
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=rpm)
    sim.run(settle_s, command_deg_s=sim.ring_speed_deg_s(), period_s=5e-3)
    n = int(round(turns * 120.0 / rpm / sim.model.opt.timestep))
    t = np.empty(n)
    with sim.installed():
        for i in range(n):
            t[i] = sim.cam_torque()  # the torque of the coming step
            sim.step(1)
    return t.mean() - p.cam.friction_torque


@pytest.mark.parametrize(
    "k, rpm, limit, tol",
    [
        (None, 1500, None, 1.2e-2),  # measured 1.2e-3 (load 2.4e-3 N m)
        (1000.0, 1500, 3.0, 3.2e-2),  # measured 3.2e-3 (0.117 N m; limit raised to hold)
        (3000.0, 1000, None, 5.7e-2),  # measured 5.7e-3 (0.023 N m)
    ],
)
def test_ripple_load_is_mujocos_mean_cam_torque(k, rpm, limit, tol):
    """<T> - T_f = (1/w0) sum |T_m|^2 / 2 Re Y(j m w0) (ripple.ripple_load) against
    the time mean of the cam torque MuJoCo applies while the governor holds the phase."""
    p = belt_params(bench(), k)
    if limit is not None:
        p = p.replace(motor__voltage_limit=limit)
    want = ripple.ripple_load(p, rpm)
    assert _mean_cam_load(p, rpm) / want - 1 == pytest.approx(0.0, abs=tol)


def test_ripple_hold_says_which_belt_loses_the_phase_at_1500_rpm():
    """ripple.ripple_hold: behind 300 N m/rad the hold needs 106 mV more than the bench
    drive's limit at 1500 rpm, behind 3000 it keeps 7.5 mV; MuJoCo, the governor alone
    for 1 s: the first reaches the voltage limit and slides to the retard stop, the
    second never touches the limit and holds within 4 crank deg."""
    lost, held = belt_params(bench(), 300.0), belt_params(bench(), 3000.0)
    h_lost, h_held = ripple.ripple_hold(lost, 1500), ripple.ripple_hold(held, 1500)
    assert h_lost["headroom_v"] == pytest.approx(-0.1060, abs=5e-4)
    assert h_held["headroom_v"] == pytest.approx(0.0075, abs=5e-4)
    assert ripple.ripple_hold(lost, 1000)["headroom_v"] > 0.45  # 0.50 V at 1000 rpm
    for p, lost_it in ((lost, True), (held, False)):
        sim = Simulator(p)
        sim.reset(phase_deg=20.0, rpm=1500)
        sim.run(1.0, command_deg_s=sim.ring_speed_deg_s(), period_s=5e-3)
        h = sim.health.summary()
        if lost_it:
            assert h["at_voltage_limit_share"] > 0.01 and h["at_retard_stop_share"] > 0.1, h
        else:
            assert h["at_voltage_limit_share"] == 0.0 and h["phase_min_deg"] > 16.0, h


def test_hold_voltage_with_the_ripple_load_is_the_motor_share_of_it():
    """The extra hold voltage is (R/K) k x the ripple load (the carrier carries k times the
    sun's torque at rest, eqs. (8)-(11))."""
    p = belt_params(bench(), 1000.0)
    h = ripple.ripple_hold(p, 1500)
    mo = p.motor
    extra = h["hold_voltage_v"] - h["friction_hold_voltage_v"]
    assert extra == pytest.approx(
        mo.resistance / mo.torque_constant * p.gears.k * h["ripple_load_nm"], rel=1e-12
    )
    assert h["limit_v"] == pytest.approx(mo.drive_voltage_limit(1500 * math.pi / 60))
