"""The governor (35) on the dcmotor, stepped as leapfrog wants (evvt_mj/physics/governor.py, "Time
stepping"): its velocity gain acts on the speed at each step's instant and a command
change acts from its instant, so T(s) and (40) converge at second order in dt."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj.params.presets import bench, paper
from evvt_mj.physics import analytic
from evvt_mj.physics.governor import max_timestep, motor_controller
from evvt_mj.sim.simulator import Simulator
from evvt_mj.validate import check_governor_loop


def _rows(dt, monkeypatch):
    import evvt_mj.validate.dynamics as v

    monkeypatch.setattr(v, "paper", lambda **kw: paper(solver__timestep=dt, **kw))
    return check_governor_loop()


@pytest.mark.parametrize("dt", [1e-4, 2e-4])
def test_governor_loop_holds_at_large_dt(dt, monkeypatch):
    """T(s) and (40) stay close at 2x and 4x the default step.  Measured: T(s) 3.4e-4,
    1.3e-3, 4.7e-3 of the final value at 5e-5, 1e-4, 2e-4 s; (40) 6.1e-6, 2.4e-5, 9.8e-5
    crank deg.  Bounds here: 10x the measured value at each dt, but never wider than
    the former ones (the validate bars of the time, 0.6 x 0.01 for T(s) and 0.01 x 0.05
    for (40)): T(s) 6e-3 at both steps (1.3x the measured value at 2e-4 s: the speed
    step's error grows as dt^2 and 2e-4 s is 4x the default step), (40) 2.4e-4 and
    5e-4 crank deg.  The `evvt validate` bars are for the default dt."""
    rows = _rows(dt, monkeypatch)
    bound = {1e-4: (6e-3, 2.4e-4), 2e-4: (6e-3, 5e-4)}[dt]
    assert rows[0].error < bound[0] and rows[1].error < bound[1], [(r.check, r.error) for r in rows]


def test_governor_loop_converges_at_second_order(monkeypatch):
    """Both errors shrink about 4x when dt halves (second order).  The former scheme (a
    command change acting half a step early) gave (40) 1.7e-3 crank deg at 5e-5 s and
    shrank 2x."""
    e = [[r.error for r in _rows(dt, monkeypatch)] for dt in (2e-4, 1e-4)]
    assert e[1][0] < e[0][0] / 3.0 and e[1][1] < e[0][1] / 3.0, e


def test_command_set_between_bare_steps_acts_from_its_instant():
    """A command set between bare mj_step calls (no mj_forward between, as a viewer loop
    does) gives the same run as through Simulator.step (which ends with mj_forward): the
    C callback takes the command held over each step from its own record.  The commands
    are the same numbers in both runs (the ring speed read once, after the reset: read
    between bare steps, :meth:`speed_now` would use a stale acceleration)."""
    out = []
    for bare in (False, True):
        sim = Simulator(paper(cam__enabled=False))
        sim.reset(phase_deg=10.0, rpm=1500.0)
        w0 = sim.ring_speed_deg_s()
        with sim.installed():
            for k in range(40):
                sim.set_command(w0 + (5.0 if k % 2 else -5.0))
                if bare:
                    mujoco.mj_step(sim.model, sim.data, nstep=5)
                else:
                    sim.step(5)
            sim.forward()
        out.append((sim.phase_deg(), sim.carrier_speed()))
    assert out[1] == pytest.approx(out[0], rel=1e-12, abs=1e-12)


def test_velocity_gain_is_applied_explicitly():
    """The dcmotor keeps no velocity gain of its own (MuJoCo would integrate it implicitly
    after the constraint solve); the callback applies kdm = (K/R)(kp + kd/tau + K)."""
    p = paper()
    ctl = motor_controller(p)
    K, R = p.motor.torque_constant, p.motor.resistance
    g = p.governor
    assert ctl.controller[2] == 0.0
    assert ctl.explicit_gain == pytest.approx(K / R * (g.kp + g.kd / g.derivative_tau + K))


@pytest.mark.parametrize("make", [paper, bench, lambda: bench(oil__temperature_c=-20.0)])
def test_timestep_beyond_the_explicit_bound_is_refused(make):
    """The explicit velocity gain and dampers are stable for (kdm + B) dt / J < 1; the
    simulator refuses dt beyond half that, naming the field, the value and the bound."""
    p = make()
    dmax = max_timestep(p)
    J = analytic.total_inertia(p)
    lam = (motor_controller(p).explicit_gain + analytic.mechanical_damping(p)) / J
    assert dmax == pytest.approx(0.5 / lam)
    Simulator(p.replace(solver__timestep=min(dmax, 5e-3) * 0.99))
    if dmax < 5e-3:
        with pytest.raises(ValueError, match=r"solver\.timestep = .*must be <= "):
            Simulator(p.replace(solver__timestep=dmax * 1.01))


def test_beyond_the_bound_the_explicit_scheme_oscillates():
    """Why the bound: with the check bypassed, a speed step at 3x the bound (lam dt = 1.5,
    past the explicit scheme's limit of 1) leaves the carrier speed jumping by rad/s from
    step to step after 50 ms (the voltage limit bounds it), while at the bound it settles."""
    import evvt_mj.sim.simulator as S

    p = paper(cam__enabled=False)
    jumps = []
    for f in (1.0, 3.0):
        dt = f * max_timestep(p)
        orig = S.max_timestep
        try:
            S.max_timestep = lambda _p: math.inf
            sim = Simulator(p.replace(solver__timestep=dt))
        finally:
            S.max_timestep = orig
        sim.reset(phase_deg=20.0, rpm=1500.0)
        sim.set_command(sim.ring_speed_deg_s() + 1.0)
        with sim.installed():
            w = []
            for _ in range(int(0.05 / dt)):
                mujoco.mj_step(sim.model, sim.data)
                w.append(float(sim.data.qvel[sim.idx.carrier_dof]))
        jumps.append(float(np.max(np.abs(np.diff(w[-10:])))))
    assert jumps[0] < 1e-4 and jumps[1] > 0.5, jumps
