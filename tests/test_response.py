"""evvt_mj.response.fit_ringdown on signals whose answer is known."""
import math

import numpy as np
import pytest

from evvt_mj.response import fit_ringdown


@pytest.mark.parametrize("w, zeta", [(2600.0, 0.04), (1300.0, 0.08), (50.0, 0.01)])
def test_fit_ringdown_recovers_a_damped_sinusoid_on_a_drift(w, zeta):
    """y = a + b t + exp(-zeta w t) (c cos wd t + d sin wd t), 20 samples per period over
    a few periods (the drift larger than the oscillation): omega and zeta back to 1e-8 and
    1e-6 relative, the level and drift too."""
    wd = w * math.sqrt(1 - zeta ** 2)
    t = 0.3 + np.arange(0, 6 * 2 * math.pi / wd, 2 * math.pi / wd / 20)
    tt = t - t[0]
    y = 1e-3 + 0.02 * tt + np.exp(-zeta * w * tt) * (-4e-4 * np.cos(wd * tt) + 1e-4 * np.sin(wd * tt))
    f = fit_ringdown(t, y)
    assert f["omega_rad_s"] == pytest.approx(w, rel=1e-8)
    assert f["zeta"] == pytest.approx(zeta, rel=1e-6)
    assert f["offset"] == pytest.approx(1e-3, rel=1e-6) and f["drift"] == pytest.approx(0.02, rel=1e-5)
    assert f["residual"] < 1e-10


def test_fit_ringdown_refuses_a_signal_that_does_not_oscillate():
    t = np.linspace(0, 1, 200)
    with pytest.raises(ValueError, match="does not oscillate"):
        fit_ringdown(t, np.exp(-t))
