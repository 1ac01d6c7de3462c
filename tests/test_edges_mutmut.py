"""Edges of the controllers, references and PRBS that mutmut found untested:
bad values refused by field, Hz references at other engine speeds, square waves past their
first period, the sample-and-hold reference, the DiscreteTF structure checks, every preset
passing its overrides on, and the PRBS's documented all-ones start.  Each kills mutants
that survived the fast tests (mutmut 3.10 on controllers/ {base, feedforward, linear,
presets, units}, evvt_mj/sim/references.py and evvt_mj/ident/prbs.py: 902 / 1121 before)."""

import control as ct
import numpy as np
import pytest

import controllers as c
from evvt_mj.sim import references as R

# --- evvt_mj/sim/references.py -------------------------------------------------------------


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: R.Step(initial_deg=float("nan")), "reference.initial_deg"),
        (lambda: R.Step(amplitude_deg=True), "reference.amplitude_deg"),
        (lambda: R.Sine(frequency_hz=0.0), "reference.frequency_hz"),
        (lambda: R.Ramps(fractions=(float("nan"), 1.0)), "reference.fractions"),
        (lambda: R.Samples(values=()), "reference.values"),
        (lambda: R.Samples(values=(1.0, float("nan"))), "reference.values"),
    ],
)
def test_bad_reference_values_are_refused(make, field):
    with pytest.raises(ValueError, match=field):
        make()


def test_samples_hold_each_value_for_one_sample_then_return():
    r = R.Samples(values=(1.0, 2.0, 3.0), sample_s=0.01, start_cycle=0)  # initial_deg 20
    # mid-samples, after the end, and the sample boundaries themselves (90 crank deg = 10 ms)
    np.testing.assert_array_equal(
        r.at_time([0.005, 0.015, 0.025, 0.035, 0.1], 1500.0), [21.0, 22.0, 23.0, 20.0, 20.0]
    )
    np.testing.assert_array_equal(r(np.array([90.0, 180.0]), 1500.0), [22.0, 23.0])
    assert R.Samples(values=np.array([[1], [2]])).values == (1.0, 2.0)


def test_hz_references_follow_the_engine_speed():
    s = R.Sine(initial_deg=20, amplitude_deg=10, frequency_hz=2.0, start_cycle=0)
    assert s(1125.0 / 3, 1500.0) == pytest.approx(25.0)  # sin(pi/6)
    assert s(2250.0) == pytest.approx(20.0, abs=1e-9)  # default rpm 1500: half period
    assert s.at_time(0.125, 3000.0) == pytest.approx(30.0)  # a quarter period at any rpm
    assert type(s(1000.0)) is float
    q = R.Square(
        initial_deg=20, amplitude_deg=10, period_cycles=None, frequency_hz=1.0, start_cycle=0
    )
    np.testing.assert_array_equal(q(np.array([1000.0, 5000.0]), 1500.0), [30.0, 10.0])


def test_square_repeats_and_switches_at_half_period():
    q = R.Square(initial_deg=20, amplitude_deg=10, period_cycles=2.0, start_cycle=1)
    assert q(720.0 + 1440.0 + 100.0) == 30.0  # second period, first half
    assert q(720.0 + 720.0) == 10.0  # the half period belongs to the second half


def test_reference_start_is_strictly_after_start_tol():
    s = R.Step(initial_deg=10, amplitude_deg=20, start_cycle=0)
    assert s(R.START_TOL_DEG) == 10.0 and s(np.array([R.START_TOL_DEG]))[0] == 10.0
    s1 = R.Step(initial_deg=10, amplitude_deg=20, start_cycle=1)
    assert s1(np.array([720.5]))[0] == 30.0  # numpy path within 1 crank deg of the start


def test_reference_factories_and_fields():
    assert R.transition(change_deg=-20.0).final_deg == 22.5
    assert R.bench_transition().start_crank_deg == 720.0
    assert R.bench_transition(start_cycle=0.5).start_crank_deg == 360.0
    assert R.Ramps(fractions=[0.5, 0.5]).fractions == (0.5, 0.5)
    assert R.cycle_seconds(1500.0) == pytest.approx(0.08)
    held = R.Reference(initial_deg=20.0)(np.array([0.0, 5000.0]))
    assert held.dtype == np.float64 and held.tolist() == [20.0, 20.0]
    assert R.Step().describe() == {
        "type": "Step",
        "initial_deg": 20.0,
        "start_cycle": 1.0,
        "amplitude_deg": 20.0,
    }
    assert R.Samples(values=(1.0, -2.0), name="prbs").describe() == {
        "type": "Samples",
        "name": "prbs",
        "initial_deg": 20.0,
        "start_cycle": 1.0,
        "sample_s": 0.005,
        "n": 2,
        "min_deg": -2.0,
        "max_deg": 1.0,
    }


# --- controllers/ -----------------------------------------------------------------------


def test_numbers_other_than_zero_do_not_add_to_a_controller():
    for x in (1.0, False):
        with pytest.raises(TypeError):
            x + c.RingSpeed()
    with pytest.raises(ValueError, match="tau_s"):
        c.PD(1.0, 0.1, tau_s=float("nan"))


def test_feedforward_gain_and_period_are_used():
    f = c.Feedforward(gain=0.5, tau_s=0.0, period_s=0.01)
    f.reset(0.0, 0.0, 0.0)
    # backward difference: 0.5 * (1 - 0) / 0.01 + ring speed 100
    assert f.update(1.0, 0.0, 100.0) == pytest.approx(150.0)
    assert c.ReferenceSlope(method="zoh").method == "zoh"


def test_discrete_tf_structure_checks():
    with pytest.raises(ValueError, match="SISO"):
        c.DiscreteTF(ct.ss([[-1.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]]))
    with pytest.raises(ValueError, match="improper"):
        c.DiscreteTF(ct.tf([0.03, 0.0], [1.0]))  # kd s
    assert c.DiscreteTF(ct.tf([1.0, 2.0], [1.0, 0.0])).integrating  # PI 1 + 2/s
    assert c.DiscreteTF(ct.tf([1.0], [1.0, 1.0])).state.tolist() == [0.0]


def test_two_state_law_steps_like_python_control():
    d = c.DiscreteTF(ct.tf([1.0], [1.0, 3.0, 2.0]), period_s=0.01)
    d.reset(0.0, 0.0, 0.0)
    y = [d.update(1.0, 0.0, 0.0) for _ in range(50)]
    ref = ct.forced_response(d.discrete, U=np.ones(50)).outputs
    np.testing.assert_allclose(y, ref, rtol=1e-12, atol=1e-15)


def test_from_coefficients_keeps_gain_period_and_method():
    d = c.DiscreteTF.from_coefficients([2.0], [1.0, 1.0], period_s=0.01, method="zoh")
    assert (d.period_s, d.method) == (0.01, "zoh")
    d.reset(0.0, 0.0, 0.0)
    y = [d.update(1.0, 0.0, 0.0) for _ in range(2000)]
    assert y[-1] == pytest.approx(2.0, rel=1e-6)  # DC gain of 2 / (s + 1)


def test_presets_pass_every_override_on():
    T = 0.01
    pd, ring = c.make("pd", period_s=T, tau_s=0.02, method="zoh", on="measurement").parts
    assert (pd.period_s, pd.tau_s, pd.method, pd.on, ring.period_s) == (
        T,
        0.02,
        "zoh",
        "measurement",
        T,
    )
    pd, ff = c.make(
        "pdff",
        period_s=T,
        tau_s=0.02,
        method="zoh",
        on="measurement",
        ff_gain=0.25,
        ff_tau_s=0.1,
        ff_method="foh",
    ).parts
    assert (pd.period_s, pd.tau_s, pd.method, pd.on) == (T, 0.02, "zoh", "measurement")
    assert (ff.slope.gain, ff.slope.tau_s, ff.slope.period_s, ff.slope.method) == (
        0.25,
        0.1,
        T,
        "foh",
    )
    occ, ff = c.make(
        "occ", period_s=T, method="zoh", ff_gain=0.25, ff_tau_s=0.1, ff_method="foh"
    ).parts
    assert (occ.period_s, occ.method) == (T, "zoh")
    assert (ff.slope.gain, ff.slope.tau_s, ff.slope.period_s, ff.slope.method) == (
        0.25,
        0.1,
        T,
        "foh",
    )
    p, ring = c.make("p-bench", period_s=T).parts
    assert p.period_s == T
    occ, ring = c.make("occ-bench", period_s=T, method="zoh").parts
    assert (occ.period_s, occ.method) == (T, "zoh")


# --- evvt_mj/ident/prbs.py --------------------------------------------------------------


def test_prbs_start_levels_and_bad_input():
    from evvt_mj.ident.prbs import TAPS, inverse_prbs, m_sequence

    for order in TAPS:  # the all-ones start: the first `order` bits are 1, level -a
        np.testing.assert_array_equal(m_sequence(order)[:order], -1.0)
    np.testing.assert_array_equal(np.abs(inverse_prbs(6)), 1.0)  # default amplitude 1
    with pytest.raises(ValueError, match="order"):
        m_sequence(7.0)
    with pytest.raises(ValueError, match="amplitude"):
        m_sequence(7, amplitude=0.0)
