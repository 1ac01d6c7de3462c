"""References of evvt_mj.sim.references: shapes in crank angle, valid at any rpm."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evvt_mj.sim import references as R


def test_transition_sec4_shape():
    # Sec. 4: 40 deg retard, 20 / 40/3 / 20/3 deg in cycles 1-3, then held
    ref = R.transition()
    ends = ref.cycle_ends(4)
    assert np.allclose(ends, 720.0 * np.arange(2, 6))
    vals = [ref(x) for x in [0.0, ref.start_crank_deg, *ends]]
    assert np.allclose(vals, [42.5, 42.5, 22.5, 22.5 - 40 / 3, 2.5, 2.5])
    # constant slope within a cycle: midpoint of cycle 2
    assert ref(ref.start_crank_deg + 1.5 * 720) == pytest.approx(22.5 - 20 / 3)


def test_bench_transition_sec73():
    ref = R.bench_transition()
    ends = ref.cycle_ends(3)
    assert np.allclose([ref(e) - 5.0 for e in ends], [10.0, 10 + 20 / 3, 20.0])


@settings(max_examples=25, deadline=None)
@given(rpm=st.floats(300, 8000))
def test_crank_defined_references_do_not_depend_on_rpm(rpm):
    ref = R.transition()
    x = np.linspace(0, 5 * 720, 97)
    assert np.allclose(ref(x, rpm), ref(x, 1500.0))
    # at_time maps time to crank angle at 6 rpm deg/s
    t = x / (6 * rpm)
    assert np.allclose(ref.at_time(t, rpm), ref(x))


def test_sine_in_hz_and_cycles():
    s = R.Sine(initial_deg=20, amplitude_deg=10, frequency_hz=2.0, start_cycle=0)
    # a quarter period at 2 Hz = 0.125 s = 1125 crank deg at 1500 rpm
    assert s(1125.0, 1500.0) == pytest.approx(30.0)
    c = R.Sine(
        initial_deg=20, amplitude_deg=10, frequency_hz=None, period_cycles=4.0, start_cycle=0
    )
    assert c(720.0) == pytest.approx(30.0)


def test_square_and_step():
    q = R.Square(initial_deg=20, amplitude_deg=10, period_cycles=2.0, start_cycle=1)
    assert q(100.0) == 20.0  # before the start
    assert q(720.0 + 100.0) == 30.0 and q(720.0 + 800.0) == 10.0
    s = R.Step(initial_deg=10, amplitude_deg=20, start_cycle=1)
    assert s(719.0) == 10.0 and s(721.0) == 30.0


def test_bad_reference_inputs_name_the_field():
    with pytest.raises(ValueError, match="reference.fractions"):
        R.Ramps(fractions=(0.5, 0.4))
    with pytest.raises(ValueError, match="reference.frequency_hz"):
        R.Sine(frequency_hz=-1.0)
    with pytest.raises(ValueError, match="give exactly one"):
        R.Sine(frequency_hz=1.0, period_cycles=2.0)
    with pytest.raises(ValueError, match="reference.start_cycle"):
        R.transition(start_cycle=-1)


@settings(max_examples=200, deadline=None)
@given(
    crank=st.one_of(
        st.floats(-100.0, 5000.0), st.sampled_from([720.0, 720.0 + 1e-7, 1440.0, 2160.0, 2880.0])
    ),
    ref=st.sampled_from(
        [
            R.transition(),
            R.transition(initial_deg=40, change_deg=-45),
            R.bench_transition(),
            R.bench_transition(change_deg=-7.5, start_cycle=0.5),
            R.Step(),
            R.Step(initial_deg=10, amplitude_deg=20, start_cycle=0),
        ]
    ),
)
def test_scalar_path_is_the_array_path_bit_for_bit(crank, ref):
    """A control instant evaluates one float without numpy; it must be the array value."""
    one = ref(crank, 1500.0)
    assert type(one) is float
    assert np.float64(one).tobytes() == ref(np.array([crank]), 1500.0)[0].tobytes()
    assert np.float64(one).tobytes() == np.float64(ref(np.float64(crank), 1500.0)).tobytes()
