"""Cam torque (Fig. 5): the C callback's formula equals the Python one; shape checks."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from evvt_mj.camtorque import c_arguments, cam_torque, lobe_centres_deg
from evvt_mj.native import cam_torque_c
from evvt_mj.params import CamLoadParams


@settings(max_examples=200, deadline=None)
@given(angle=st.floats(-2000, 2000), ncyl=st.integers(1, 8),
       amp=st.floats(0, 10), pre=st.floats(0, 5), dur=st.floats(10, 700))
def test_c_equals_python(angle, ncyl, amp, pre, dur):
    cam = CamLoadParams(n_cylinders=ncyl, lobe_amplitude=amp, preload_torque=pre,
                        lobe_duration_deg=dur)
    c, lobes = c_arguments(cam)
    assert cam_torque_c(c, lobes, angle) == pytest.approx(float(cam_torque(angle, cam)),
                                                          abs=1e-9)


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
    assert float(cam_torque(c - d / 4, cam)) == pytest.approx(cam.preload_torque + cam.lobe_amplitude)
    assert float(cam_torque(c + d / 2 + 1.0, cam)) == 0.0


def test_disabled_is_zero():
    assert not np.any(cam_torque(np.arange(720.0), CamLoadParams(enabled=False)))
