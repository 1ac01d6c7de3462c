"""Sinusoid measurement of Table 6 against the linear closed loop."""

import control as ct
import numpy as np
import pytest

from controllers import DEG_S_PER_BENCH_UNIT
from controllers.presets import BENCH_P_KP
from evvt_mj.params.presets import bench
from evvt_mj.physics import analytic
from evvt_mj.studies.benchstudy import fit_sinusoid, make_controller, sine_response, unwrap_lags


def test_fit_sinusoid_is_exact_on_a_sinusoid():
    t = np.linspace(0, 2, 301)
    a, ph, c = fit_sinusoid(t, 3 * np.sin(2 * np.pi * 1.5 * t - 0.7) + 2, 1.5)
    assert (a, ph, c) == pytest.approx((3.0, -0.7, 2.0), abs=1e-10)


def test_unwrap_lags_follows_the_branch():
    np.testing.assert_allclose(unwrap_lags([5, 90, 170, -160, -100]), [5, 90, 170, 200, 260])


def test_sine_response_matches_the_linear_closed_loop_of_60():
    """P law (60) at 1000 rpm, 0.4 Hz: the measured magnitude and lag agree with the
    closed loop of (60) around the preset's transfer function, delayed by the sampling
    (half the 30 ms sensor period + half the 5 ms control period), within 0.05 / 5 deg."""
    r = sine_response("P", 1000, 0.4, settle_s=2.0, periods=2)
    G = analytic.plant(bench()) * DEG_S_PER_BENCH_UNIT
    T = ct.feedback(G * BENCH_P_KP, 1)
    w = 2 * np.pi * 0.4
    v = T(1j * w) * np.exp(-1j * w * (0.015 + 0.0025))
    assert r["mag"] == pytest.approx(abs(v), abs=0.05)
    assert r["lag_deg"] == pytest.approx(-np.degrees(np.angle(v)), abs=5.0)


def test_make_controller_names():
    assert make_controller("P").period_s == 0.005
    with pytest.raises(ValueError, match="OCC-ID"):
        make_controller("OCC-ID")
    with pytest.raises(ValueError, match="controller = 'X'"):
        make_controller("X")
