"""The governor (35) on the dcmotor: the implicit / explicit split of its velocity gain
makes the carrier's fast pole exact per step, so T(s) holds at large dt."""
import math

import pytest

from evvt_mj import analytic
from evvt_mj.governor import implicit_share, motor_controller
from evvt_mj.presets import bench, paper
from evvt_mj.validate import check_governor_loop


@pytest.mark.parametrize("x", [1e-7, 5e-4, 1e-3, 2e-3, 0.034, 0.27, 1.0, 7.0])
def test_split_step_is_the_exact_zero_order_hold(x):
    """Scalar mode J w' = -c w + f, x = c dt / J: implicit share x_i, explicit x - x_i.
    One step's decay and its response to a held force equal the exact solution."""
    xi = implicit_share(x)
    xe = x - xi
    assert (1 - xe) / (1 + xi) == pytest.approx(math.exp(-x), rel=1e-12, abs=1e-15)
    assert x / (1 + xi) == pytest.approx(1 - math.exp(-x), rel=1e-9)   # forcing, times c/J
    assert 0.5 * x <= xi < x


@pytest.mark.parametrize("make,dt", [(paper, 2.5e-5), (paper, 1e-4), (bench, 1e-4),
                                     (lambda: bench().replace(oil__temperature_c=-20.0), 1e-4)])
def test_motor_controller_split_sums_to_the_gain(make, dt):
    p = make().replace(solver__timestep=dt)
    ctl = motor_controller(p)
    K, R = p.motor.torque_constant, p.motor.resistance
    kdm = K / R * (ctl.kpv + K)
    kdm_i = ctl.controller[2]
    assert 0.0 <= kdm_i <= kdm
    assert kdm_i + ctl.explicit_gain == pytest.approx(kdm, rel=1e-12)
    J, B = analytic.total_inertia(p), analytic.mechanical_damping(p)
    x = (kdm + B) * dt / J
    if kdm_i > 0:
        assert (kdm_i + B) * dt / J == pytest.approx(implicit_share(x), rel=1e-9)


@pytest.mark.parametrize("dt", [1e-4, 2e-4])
def test_governor_loop_holds_at_large_dt(dt, monkeypatch):
    """T(s) within its 1 % bar (the bar of `evvt validate`) at 4x and 8x the old step."""
    import evvt_mj.validate as v
    monkeypatch.setattr(v, "paper", lambda **kw: paper(solver__timestep=dt, **kw))
    rows = check_governor_loop()
    assert all(r.passed for r in rows), [(r.check, r.error) for r in rows]
    assert rows[0].error < 0.1 * rows[0].tolerance
