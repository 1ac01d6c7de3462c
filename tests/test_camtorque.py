"""Cam torque (Fig. 5): the C callback's formula equals the Python one; shape checks."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evvt_mj.mjmodel.native import cam_torque_c, cam_torque_mean_c
from evvt_mj.params.groups import CamLoadParams
from evvt_mj.physics.camtorque import (
    c_arguments,
    cam_torque,
    cam_torque_mean,
    lobe_centres_deg,
    step_interval,
)


@settings(max_examples=200, deadline=None)
@given(
    angle=st.floats(-2000, 2000),
    ncyl=st.integers(1, 8),
    amp=st.floats(0, 10),
    pre=st.floats(0, 5),
    dur=st.floats(10, 700),
)
def test_c_equals_python(angle, ncyl, amp, pre, dur):
    cam = CamLoadParams(
        n_cylinders=ncyl, lobe_amplitude=amp, preload_torque=pre, lobe_duration_deg=dur
    )
    c, lobes = c_arguments(cam)
    assert cam_torque_c(c, lobes, angle) == pytest.approx(float(cam_torque(angle, cam)), abs=1e-9)


def test_mean_is_friction_and_period():
    cam = CamLoadParams()
    x = np.linspace(0, 720, 72001)[:-1]
    t = cam_torque(x, cam)
    assert t.mean() == pytest.approx(cam.friction_torque, abs=1e-3)
    # 4 cylinders 180 deg apart: period 180 crank deg
    assert np.allclose(cam_torque(x + 180.0, cam), t, atol=1e-9)
    assert len(lobe_centres_deg(cam)) == 8


def test_preload_steps_and_profile():
    cam = CamLoadParams(n_cylinders=1, friction_torque=0.0, valves_exhaust=0)
    c = cam.intake_centre_deg
    d = cam.lobe_duration_deg
    just_open = float(cam_torque(c - d / 2 + 1e-6, cam))
    just_past_peak = float(cam_torque(c + 1e-6, cam))
    assert just_open == pytest.approx(cam.preload_torque, abs=1e-4)
    assert just_past_peak == pytest.approx(-cam.preload_torque, abs=1e-4)
    assert float(cam_torque(c - d / 4, cam)) == pytest.approx(
        cam.preload_torque + cam.lobe_amplitude
    )
    assert float(cam_torque(c + d / 2 + 1.0, cam)) == 0.0


def test_disabled_is_zero():
    assert not np.any(cam_torque(np.arange(720.0), CamLoadParams(enabled=False)))


# -- the step mean (what the passive callback applies per physics step) ---------------------
def _brute_mean(a0, sweep, cam, n=400_000):
    """Midpoint-rule mean of the point profile over a0 .. a0 + sweep."""
    x = a0 + sweep * (np.arange(n) + 0.5) / n
    return float(cam_torque(x, cam).mean())


@settings(max_examples=200, deadline=None)
@given(
    angle=st.floats(-2000, 2000),
    sweep=st.floats(-800, 800),
    ncyl=st.integers(1, 8),
    amp=st.floats(0, 10),
    pre=st.floats(0, 5),
    dur=st.floats(10, 700),
)
def test_mean_c_equals_python(angle, sweep, ncyl, amp, pre, dur):
    cam = CamLoadParams(
        n_cylinders=ncyl, lobe_amplitude=amp, preload_torque=pre, lobe_duration_deg=dur
    )
    c, lobes = c_arguments(cam)
    py = float(cam_torque_mean(angle, sweep, cam))
    assert cam_torque_mean_c(c, lobes, angle, sweep) == pytest.approx(py, abs=1e-9)


@pytest.mark.parametrize(
    "a0,sweep",
    [
        (0.0, 0.36),
        (109.7, 0.6),
        (110.0, 3.0),
        (-10.0, 50.0),
        (347.3, -2.5),
        (229.99, 0.02),
        (5.0, 720.0),
        (100.0, 1000.0),
        (1e5 + 0.3, 1.8),
    ],
)
def test_mean_equals_brute_force(a0, sweep):
    cam = CamLoadParams()
    # midpoint rule: error <= (jumps x 2P + slope) x |sweep| / n, far below the 1e-4 bar
    assert float(cam_torque_mean(a0, sweep, cam)) == pytest.approx(
        _brute_mean(a0, sweep, cam), abs=1e-4
    )


def test_mean_across_a_preload_step():
    """A step straddling a lobe's middle (the +P -> -P event) gets the split mean."""
    cam = CamLoadParams(n_cylinders=1, friction_torque=0.0, valves_exhaust=0, lobe_amplitude=0.0)
    c = cam.intake_centre_deg
    assert float(cam_torque_mean(c - 0.25, 1.0, cam)) == pytest.approx(
        -0.5 * cam.preload_torque, abs=1e-12
    )
    assert float(cam_torque_mean(c + 0.5, -1.0, cam)) == pytest.approx(0.0, abs=1e-12)


def test_mean_tends_to_point_value_and_zero_sweep():
    cam = CamLoadParams()
    c, lobes = c_arguments(cam)
    for a in (13.0, 200.0, 471.0):
        assert cam_torque_mean_c(c, lobes, a, 0.0) == cam_torque_c(c, lobes, a)
        assert float(cam_torque_mean(a, 1e-6, cam)) == pytest.approx(
            float(cam_torque(a, cam)), abs=1e-5
        )
    # a whole cycle (or many) averages to the friction torque
    assert float(cam_torque_mean(37.0, 720.0, cam)) == pytest.approx(cam.friction_torque, abs=1e-12)
    assert not np.any(cam_torque_mean(np.arange(5.0), 0.5, CamLoadParams(enabled=False)))


def test_simulator_applies_the_step_mean():
    """The stored cam torque (userdata UD_CAM) is the mean over one step's sweep (sun speed x
    dt) centred on the current camshaft angle, and it is the force on the sun."""
    from evvt_mj.sim.simulator import Simulator

    sim = Simulator()
    sim.reset(phase_deg=20.0, rpm=3000.0)
    sim.step(37)
    dt = sim.model.opt.timestep
    qv = sim.data.qvel[sim.idx.sun_dof]  # the sun's half-step speed
    sweep = np.degrees(qv) * 2.0 * dt
    start, sw = step_interval(sim.cam_angle_deg(), qv, dt)
    assert (start, sw) == pytest.approx((sim.cam_angle_deg() - 0.5 * sweep, sweep), abs=1e-12)
    want = float(cam_torque_mean(start, sweep, sim.params.cam))
    forward = float(cam_torque_mean(sim.cam_angle_deg(), sweep, sim.params.cam))
    assert abs(want - forward) > 1e-6  # the two intervals are told apart here
    assert sim.cam_torque() == pytest.approx(want, abs=1e-9)


@pytest.mark.parametrize("preset", ["paper", "bench"])
def test_bound_c_cam_torque_agrees_with_numpy_on_a_dense_grid(preset):
    """The analytic plant's cam torque (the C point formula, arrays bound once) is the
    numpy formula of Fig. 5 at every angle, lobe edges and both rotations included."""
    from evvt_mj.mjmodel.native import CamTorque
    from evvt_mj.params import presets
    from evvt_mj.physics.camtorque import c_arguments, lobe_centres_deg

    cam = presets.PRESETS[preset]().cam
    f = CamTorque(*c_arguments(cam))
    edges = np.concatenate(
        [lobe_centres_deg(cam) + s * cam.lobe_duration_deg / 2 for s in (-1.0, 0.0, 1.0)]
    )
    x = np.concatenate([np.linspace(-1440.0, 2880.0, 40001), edges, edges + 1e-9, edges - 1e-9])
    c = np.array([f(float(a)) for a in x])
    np.testing.assert_allclose(c, cam_torque(x, cam), rtol=0, atol=1e-12)
    assert f(np.float64(100.0)) == f(100.0)


def test_bound_c_cam_torque_refuses_bad_arrays():
    from evvt_mj.mjmodel.native import CamTorque

    with pytest.raises(ValueError, match="5 numbers"):
        CamTorque([1.0, 2.0], [0.0])
