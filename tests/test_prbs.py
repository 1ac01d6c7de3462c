"""PRBS and inverse PRBS, eqs. (45)-(52)."""

import numpy as np
import pytest

from evvt_mj.ident.prbs import TAPS, circular_autocorrelation, inverse_prbs, m_sequence


@pytest.mark.parametrize("order", sorted(TAPS))
def test_m_sequence_is_maximal(order):
    u = m_sequence(order)
    m = 2**order - 1
    assert len(u) == m
    # maximal: the register visits every non-zero state, so the levels balance to 1
    assert u.sum() == pytest.approx(-1.0)  # 2^(n-1) ones (level -1) vs 2^(n-1)-1 zeros
    R = circular_autocorrelation(u)
    assert R[0] == pytest.approx(1.0)
    assert np.allclose(R[1:], -1.0 / m)  # two-level autocorrelation


@pytest.mark.parametrize("order", sorted(TAPS))
def test_inverse_prbs_properties_eq52(order):
    a = 10.0
    u = inverse_prbs(order, a)
    m = 2**order - 1
    assert len(u) == 2 * m  # period 2m
    assert u.mean() == pytest.approx(0.0, abs=1e-12)
    assert np.array_equal(u[m:], -u[:m])  # u(k) = -u(k + m)
    R = circular_autocorrelation(u)
    tau = np.arange(2 * m)
    assert R[0] == pytest.approx(a**2)
    assert R[m] == pytest.approx(-(a**2))
    other = (tau != 0) & (tau != m)
    even, odd = other & (tau % 2 == 0), other & (tau % 2 == 1)
    assert np.allclose(R[even], -(a**2) / m)
    assert np.allclose(R[odd], a**2 / m)


def test_a_non_maximal_tap_set_would_be_caught():
    # the taps 9,11,12,13 found in one public table give period 930, not 8191: the
    # two-level autocorrelation test above is what rejects such a set
    import evvt_mj.ident.prbs as P

    saved = P.TAPS[13]
    try:
        P.TAPS[13] = (9, 11, 12, 13)
        R = circular_autocorrelation(m_sequence(13))
        assert not np.allclose(R[1:], -1.0 / 8191)
    finally:
        P.TAPS[13] = saved


def test_bad_inputs():
    with pytest.raises(ValueError, match="order"):
        m_sequence(5)
    with pytest.raises(ValueError, match="amplitude"):
        inverse_prbs(7, -1.0)
