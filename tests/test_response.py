"""evvt_mj.analysis.response on signals whose answer is known: fit_ringdown, and settling_time
pinned to the sample (hand-made signals, and a closed-loop step pinned to the cam sensor
event at which the measured phase enters its 2 % band for good)."""

import math

import numpy as np
import pytest

from evvt_mj.analysis.response import fit_ringdown, settling_time


@pytest.mark.parametrize("w, zeta", [(2600.0, 0.04), (1300.0, 0.08), (50.0, 0.01)])
def test_fit_ringdown_recovers_a_damped_sinusoid_on_a_drift(w, zeta):
    """y = a + b t + exp(-zeta w t) (c cos wd t + d sin wd t), 20 samples per period over
    a few periods (the drift larger than the oscillation): omega and zeta back to 1e-8 and
    1e-6 relative, the level and drift too."""
    wd = w * math.sqrt(1 - zeta**2)
    t = 0.3 + np.arange(0, 6 * 2 * math.pi / wd, 2 * math.pi / wd / 20)
    tt = t - t[0]
    y = (
        1e-3
        + 0.02 * tt
        + np.exp(-zeta * w * tt) * (-4e-4 * np.cos(wd * tt) + 1e-4 * np.sin(wd * tt))
    )
    f = fit_ringdown(t, y)
    assert f["omega_rad_s"] == pytest.approx(w, rel=1e-8)
    assert f["zeta"] == pytest.approx(zeta, rel=1e-6)
    assert f["offset"] == pytest.approx(1e-3, rel=1e-6) and f["drift"] == pytest.approx(
        0.02, rel=1e-5
    )
    assert f["residual"] < 1e-10


def test_fit_ringdown_refuses_a_signal_that_does_not_oscillate():
    t = np.linspace(0, 1, 200)
    with pytest.raises(ValueError, match="does not oscillate"):
        fit_ringdown(t, np.exp(-t))


# -- settling_time, exact to the sample ---------------------------------------------------
# Times on a grid of 0.125 s and bands of exact binary width, so every expected value
# below is exact: the settling time is t[k] - t_step for the first sample k from which the
# signal stays within the band (|y - y1| <= band |y1 - y0|) to the end of the record.

#: 12 samples, 0.125 s apart, from 0.
T8 = np.arange(12) * 0.125


def test_settling_time_leaving_the_band_again_counts_from_the_last_entry():
    """A step 0 -> 8 at t = 0.25 s, band 0.25 (+-2): inside at 0.5 and 0.625 s, out again
    at 0.75 s (11, an overshoot of 3), on the band's edge at 0.875 s (10: inside, the band
    is closed) and inside to the end: settled at 0.875 s, 0.625 s after the step."""
    y = np.array([0, 0, 0, 4, 7, 9, 11, 10, 9.5, 8, 7.5, 8], dtype=float)
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.25, band=0.25) == 0.625
    # the same with the default 2 % band on a step of 50 (+-1): out at 0.75 s, in from 0.875 s
    z = np.array([0, 0, 0, 20, 49.5, 50.5, 51.5, 50.9, 49.1, 50, 50.2, 50], dtype=float)
    assert settling_time(T8, z, 0.0, 50.0, t_step=0.25) == 0.625


def test_settling_time_entering_at_the_last_sample():
    """Out of the band until the second-to-last sample: settled at the last one."""
    y = np.array([0, 0, 0, 4, 7, 9, 11, 10, 9.5, 8, 5.0, 8], dtype=float)
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.25, band=0.25) == 1.375 - 0.25


def test_settling_time_ending_outside_the_band_is_nan():
    """Settled for a while, then out at the last sample: not settled within the record."""
    y = np.array([0, 0, 0, 4, 7, 8, 8, 8, 8, 8, 8, 10.5], dtype=float)
    assert math.isnan(settling_time(T8, y, 0.0, 8.0, t_step=0.25, band=0.25))
    assert math.isnan(settling_time(T8, np.zeros(12), 0.0, 8.0, t_step=0.25))  # never moved
    assert math.isnan(settling_time(T8, np.full(12, 8.0), 0.0, 8.0, t_step=2.0))  # no sample after


def test_settling_time_always_inside_is_the_first_sample_from_the_step():
    """A signal inside the band at every sample (before the step too): the first sample
    at or after the step, 0 if one is at the step itself."""
    y = np.full(12, 8.0)
    y[::2] += 1.5  # ripple inside the band (+-2)
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.25, band=0.25) == 0.0
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.3, band=0.25) == 0.375 - 0.3
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.0, band=0.25) == 0.0


def test_settling_time_ignores_the_samples_before_the_step():
    """Samples before ``t_step`` (far out of the band) do not count, whatever their
    number; the clock starts at ``t_step``, not at the first sample after it."""
    y = np.array([-40, 30, -7, 8.5, 8, 7.5, 8, 8, 8, 8, 8, 8], dtype=float)
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.3, band=0.25) == 0.375 - 0.3
    # out once after the step (at 0.5 s): in from 0.625 s
    y[4] = 11.0
    assert settling_time(T8, y, 0.0, 8.0, t_step=0.3, band=0.25) == 0.625 - 0.3
    # the same samples after the step, with 0, 1 or 6 samples before it
    for lead in (0, 1, 6):
        t = np.concatenate([np.linspace(-1.0, 0.25, lead), T8[3:]])
        z = np.concatenate([np.full(lead, -40.0), y[3:]])
        assert settling_time(t, z, 0.0, 8.0, t_step=0.3, band=0.25) == 0.625 - 0.3


def test_settling_time_of_a_step_down_with_uneven_samples():
    """A retard step 30 -> 10 (band +-0.4): inside at 0.25 s, below the band at 0.3 s (an
    undershoot of 0.5), inside from 0.7 s; samples unevenly spaced, as the cam sensor's
    events are at a changing speed."""
    t = np.array([0.0, 0.1, 0.25, 0.3, 0.7, 0.75, 0.9, 1.2])
    y = np.array([30.0, 20.0, 10.2, 9.5, 10.3, 9.9, 10.1, 10.0])
    assert settling_time(t, y, 30.0, 10.0, t_step=0.1) == 0.7 - 0.1
    assert settling_time(t, y, 30.0, 10.0, t_step=0.05) == 0.7 - 0.05
    y[3] = 9.7  # no undershoot out of the band: from 0.25 s
    assert settling_time(t, y, 30.0, 10.0, t_step=0.1) == 0.25 - 0.1


# -- a closed-loop step, pinned to the sensor's events -----------------------------------

#: The closed-loop step's length [s]: the paper preset's occ step (10 -> 30 crank deg at
#: 0.08 s, 1500 rpm) settles within 2 % at 0.498 s after the step (measured), and stays
#: (overshoot 0.31 % < 2 %), so 1 s leaves 0.42 s of events inside the band.
STEP_RUN_S = 1.0


@pytest.fixture(scope="module")
def step_run():
    from evvt_mj.sim.closedloop import run_closed_loop
    from evvt_mj.sim.runs import setup_run

    s = setup_run({"controller": "occ", "reference": "step", "duration": STEP_RUN_S}, "paper")
    run = run_closed_loop(
        s.controller, s.reference, s.params, rpm=s.rpm, plant=s.plant, duration_s=s.duration
    )
    return s, run


def test_step_run_settling_time_is_the_sensor_event_entering_the_band(step_run):
    """The sweep's ``settling_s`` (:func:`evvt_mj.sim.metrics.run_metrics`, from the
    sensor's events: time, measured phase) of a short occ step on the paper preset is the
    time of the event after the last one outside the 2 % band, minus the step's time,
    exactly; found here by a plain loop over the events."""
    from evvt_mj.sim.metrics import run_metrics
    from evvt_mj.sim.references import crank_rate_deg_s

    s, run = step_run
    ref = s.reference
    t_step = ref.start_crank_deg / crank_rate_deg_s(s.rpm)
    y0, y1 = ref.initial_deg, ref.initial_deg + ref.amplitude_deg
    half_width = 0.02 * abs(y1 - y0)  # 0.4 crank deg
    events = [(float(te), float(meas)) for te, _, meas in run.events if te >= t_step]
    last_out = None
    for j, (_, meas) in enumerate(events):
        if abs(meas - y1) > half_width:
            last_out = j
    assert last_out is not None and last_out > 0  # the step starts outside the band
    assert len(events) - last_out > 10  # settled well before the end
    expected = events[last_out + 1][0] - t_step
    assert 0.3 < expected < 0.7  # measured 0.498 s
    gap = events[last_out + 1][0] - events[last_out][0]
    assert gap > 0.01  # events 20 ms apart: a sample off shows
    m = run_metrics(run, ref)
    assert m["settling_s"] == expected
    assert settling_time(run.events[:, 0], run.events[:, 2], y0, y1, t_step) == expected
