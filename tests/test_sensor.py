"""Cam position sensor: slot events in camshaft angle, quantisation, noise."""

import numpy as np
import pytest

import controllers as C
from evvt_mj import paper
from evvt_mj.params.groups import SensorParams
from evvt_mj.physics.sensor import CamSensor, crossings
from evvt_mj.sim.closedloop import run_closed_loop
from evvt_mj.sim.references import Step
from evvt_mj.sim.simulator import Simulator


@pytest.mark.parametrize("slots", [4, 8, 16])
def test_mujoco_events_sit_on_the_slots(slots):
    # phasing at a constant rate: each event must satisfy crank + phase = slot0 + j pitch
    p = paper(sensor__slots=slots, sensor__offset_deg=30.0)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=1500.0)
    sim.run(0.1, command_deg_s=sim.ring_speed_deg_s() + 40.0)
    ev = sim.sensor_events()
    pitch = 720.0 / slots
    assert len(ev) == pytest.approx(0.1 * 9000 / pitch, abs=1)
    for t, ph in ev:
        # the crank angle is 2 x ring angle; the ring runs at its servo speed (3 rpm deg/s)
        resid = (9000.0 * t + ph - (10.0 + 30.0)) / pitch
        # bar: the nominal crank angle 9000 t ignores the ring servo's few-mdeg lag
        assert abs(resid - round(resid)) * pitch < 5e-3  # crank deg
    assert sim.sensor_events() == []  # consumed


def test_events_are_inside_the_step_not_on_a_clock():
    # event times are not multiples of dt or of the 5 ms period
    p = paper(sensor__slots=4, sensor__offset_deg=7.3, cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=2000.0)
    sim.advance(0.05)
    t = np.array([e[0] for e in sim.sensor_events()])
    dt = sim.model.opt.timestep
    assert np.all(np.abs(t / dt - np.round(t / dt)) > 1e-3)
    # held phase: events at crank = offset + j 180 exactly, crank rate 12000 deg/s
    assert np.allclose(t * 12000.0, 7.3 + 180.0 * np.arange(len(t)), atol=5e-3)


def test_crossings_rule():
    assert crossings(0.0, 100.0, 10.0, 180.0) == [(0, 0.1)]
    assert crossings(170.0, 200.0, 10.0, 180.0) == [(1, 2.0 / 3.0)]
    assert crossings(100.0, 90.0, 10.0, 180.0) == []  # backwards: none
    assert len(crossings(0.0, 400.0, 10.0, 180.0)) == 3


def test_quantisation_and_noise():
    s = CamSensor(SensorParams(resolution_deg=1 / 64))
    assert s.measure(10.01) == pytest.approx(np.round(10.01 * 64) / 64)
    assert s.quantise(0.0078) == 0.0 and s.quantise(0.0079) == pytest.approx(1 / 64)
    noisy = CamSensor(SensorParams(resolution_deg=0.0, noise_deg=0.5, seed=3))
    noisy.reset(0.0)
    a = np.array([noisy.measure(0.0) for _ in range(4000)])
    assert abs(a.mean()) < 0.03 and a.std() == pytest.approx(0.5, rel=0.05)
    noisy.reset(0.0)
    assert noisy.measure(0.0) == a[0]  # seeded: reset repeats
    # the noise is the seed's normal stream from the first noisy measurement on
    want = np.random.default_rng(3).normal(0.0, 0.5, size=4000)
    assert a.tobytes() == want.tobytes()


def test_measurement_seen_by_the_loop_is_the_quantised_event_phase():
    p = paper(cam__enabled=False, sensor__slots=8)
    run = run_closed_loop(
        C.presets.paper_pd(),
        Step(initial_deg=10.0, amplitude_deg=5.0),
        p,
        rpm=1500.0,
        plant="analytic",
        duration_s=0.2,
    )
    ev = run.events
    assert np.allclose(ev[:, 2], np.round(ev[:, 1] * 64) / 64)
    # every controller sample uses the latest event at or before it
    tr = run.trajectory
    for t, m in zip(tr.t_s[1:], tr.measured_deg[1:]):
        before = ev[ev[:, 0] <= t + 1e-12]
        assert m == (before[-1, 2] if len(before) else pytest.approx(10.0))


def test_bad_sensor_params():
    with pytest.raises(ValueError, match="sensor.slots"):
        SensorParams(slots=0)
    with pytest.raises(ValueError, match="sensor.noise_deg"):
        SensorParams(noise_deg=-1)
