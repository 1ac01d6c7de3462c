"""The Table 5 identification experiment on the bench preset."""

import control as ct
import numpy as np
import pytest

from controllers import DEG_S_PER_BENCH_UNIT
from evvt_mj.ident.experiment import (
    d2c_tustin,
    describe_tf,
    identify_experiment,
    prbs_reference,
    run_experiment,
)
from evvt_mj.params.presets import bench
from evvt_mj.physics import analytic


@pytest.fixture(scope="module")
def exp_1500():
    # a quarter of Table 5's record (order 11 instead of 13) keeps the test short
    return run_experiment(bench(), 1500, order=11)


@pytest.mark.slow
def test_experiment_is_multirate_as_table5(exp_1500):
    e = exp_1500
    assert e.output_sample_s == pytest.approx(0.020, rel=1e-3)  # 4 slots at 1500 rpm
    assert len(e.u) == 2 * (2**11 - 1)
    assert abs(np.mean(e.u)) < 1e-12 and np.max(np.abs(e.u)) == pytest.approx(10.0)
    assert np.all(np.diff(e.y_index) >= 3) and e.y_index.max() < len(e.u)


@pytest.mark.slow
def test_identified_plant_matches_the_presets_own_transfer_function(exp_1500):
    """Eq. (44) on the identified H recovers the preset's plant ((40) structure with the
    bench governor) within 1 dB / 6 deg over 0.3-30 rad/s, integrator included."""
    r = identify_experiment(exp_1500, order=4, n_markov_output=100)
    own = analytic.plant(bench()) * DEG_S_PER_BENCH_UNIT
    w = np.logspace(np.log10(0.3), np.log10(30), 40)
    ratio = r.plant(1j * w) / own(1j * w)
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) < 1.0
    assert np.max(np.abs(np.degrees(np.angle(ratio)))) < 6.0
    poles = np.array([complex(*p) for p in describe_tf(r.plant)["poles"]])
    assert np.min(np.abs(poles)) < 0.05  # the integrator of (5)
    pair = poles[np.abs(poles.imag) > 1][0]
    own_pair = [p for p in own.poles() if abs(p.imag) > 1][0]
    assert abs(abs(pair) - abs(own_pair)) / abs(own_pair) < 0.1


@pytest.mark.slow
def test_short_impulse_response_loses_the_integrator(exp_1500):
    """Too few Markov parameters (0.5 s at 5 ms) turn the integrator into slow poles
    away from 0 (here one on the right half-axis) with a finite DC gain: what (56) shows."""
    r = identify_experiment(exp_1500, order=4, n_markov_output=25)  # 100 at 5 ms
    poles = np.array([complex(*p) for p in describe_tf(r.plant)["poles"]])
    slow = poles[np.abs(poles) < 1.0]
    assert len(slow) >= 1 and np.min(np.abs(slow)) > 0.1
    assert np.isfinite(describe_tf(r.plant)["dc_gain"])


def test_d2c_tustin_inverts_tustin_sampling():
    G = ct.tf([2.0, 3.0], [1.0, 2.0, 100.0, 0.0])
    back = d2c_tustin(ct.sample_system(G, 0.005, "tustin"))
    w = np.logspace(-1, 2, 20)
    np.testing.assert_allclose(back(1j * w), G(1j * w), rtol=1e-7)


def test_prbs_reference_levels():
    r = prbs_reference(order=6, amplitude_deg=10.0, centre_deg=20.0)
    assert len(r.values) == 126 and set(np.unique(r.values)) == {-10.0, 10.0}
    assert r.initial_deg == 20.0 and r.sample_s == 0.005


def test_experiment_defaults_are_table5():
    """The library's experiment defaults (evvt_mj.ident) restate Table 5, which the studies
    hold as the paper's data (evvt_mj.studies.benchdata): the two must agree."""
    from evvt_mj.ident import experiment as E
    from evvt_mj.studies.benchdata import TABLE5

    for row in TABLE5.values():
        assert row["input_sample_s"] == E.SAMPLE_S
        assert row["prbs_order"] == E.ID_ORDER
        assert row["markov"] == E.ID_MARKOV_OUTPUT
        assert row["order"] == 4
    assert E.prbs_length_s() == pytest.approx(81.91)  # Table 5 prints 81.88 s
    with pytest.raises(ValueError, match=r"^rpm = 1234: one engine cycle"):
        E.check_rpm(1234.0)
