"""The planetary speed relations of evvt_mj.physics.kinematics, eqs. (1), (2), (5), (9), each
against a hand calculation from the tooth counts and against the MuJoCo model's own
constrained motion (two independent sides)."""

import numpy as np
import pytest

from evvt_mj.params.presets import paper
from evvt_mj.physics import kinematics as K
from evvt_mj.sim.simulator import Simulator


# -- by hand: 30/60/15 teeth ------------------------------------------------------------------
def test_sun_speed_by_hand_eq2():
    """Ring held: the sun turns (nr/ns + 1) = 3 times the carrier, the same way (the
    planets roll inside the fixed ring); carrier held: the sun turns -nr/ns = -2 times
    the ring (a fixed-carrier train reverses); all locked together: one rigid speed."""
    assert K.sun_speed(0.0, 1.0) == pytest.approx(3.0)
    assert K.sun_speed(1.0, 0.0) == pytest.approx(-2.0)
    assert K.sun_speed(2.5, 2.5) == pytest.approx(2.5)
    assert K.sun_speed(0.0, 1.0, sun_teeth=24, ring_teeth=72) == pytest.approx(4.0)


def test_planet_speed_by_hand_eq9():
    """Carrier held, sun at 1: the planet spins -ns/np = -2 (an external mesh reverses);
    locked: the planet turns with the carrier."""
    assert K.planet_speed(0.0, 1.0) == pytest.approx(-2.0)
    assert K.planet_speed(1.5, 1.5) == pytest.approx(1.5)
    assert K.planet_speed(0.0, 1.0, sun_teeth=24, planet_teeth=24) == pytest.approx(-1.0)


def test_willis_residual_zero_only_on_meshing_speeds_eq1():
    wr, wc = np.array([0.0, 1.0, 78.5]), np.array([1.0, 0.0, 80.0])
    assert np.allclose(K.willis_residual(wr, wc, K.sun_speed(wr, wc)), 0.0)
    assert K.willis_residual(0.0, 1.0, 3.0 + 1e-3) == pytest.approx(1e-3)


def test_phase_rate_by_hand_eq5():
    """Carrier 1 rad/s faster than the ring: the sun gains (nr/ns + 1) rad/s on the ring,
    i.e. 3 cam rad/s = 2 x 3 x 180/pi crank deg/s; a carrier slower than the ring retards."""
    assert K.phase_rate_deg(0.0, 1.0) == pytest.approx(6.0 * 180.0 / np.pi)
    assert K.phase_rate_deg(10.0, 9.0) == pytest.approx(-6.0 * 180.0 / np.pi)
    assert K.phase_rate_deg(5.0, 5.0) == 0.0


def test_phase_from_speeds_integrates_exactly_for_linear_speeds():
    """The trapezoidal rule is exact for speeds linear in time."""
    t = np.linspace(0.0, 2.0, 41)
    wr = np.full_like(t, 78.5)
    wc = 78.5 + 0.01 * t  # carrier speeding up linearly
    ph = K.phase_from_speeds_deg(t, wr, wc, phase0_deg=10.0)
    want = 10.0 + np.degrees(6.0 * 0.01 * t**2 / 2.0)
    assert np.allclose(ph, want, rtol=0, atol=1e-12)


# -- against the model's constrained motion --------------------------------------------------
def test_relations_hold_on_the_mujoco_model():
    """Phasing run (cam off): the model's sun and planet speeds against eqs. (2) and (9)
    from its ring and carrier speeds, and its phase against eq. (5) integrated from them.
    Sampled at every physics step (the trapezoid of eq. (5) on coarser samples misses the
    fast governor pole's curvature), clear of the end stops.  Measured: sun 2.9e-10 and
    planet 1.6e-11 of the ring speed, phase 1.0e-4 crank deg; bounds 10x."""
    p = paper(cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=1500.0)
    dt = p.solver.timestep
    tr = sim.run(
        0.3, command_deg_s=lambda t, s: s.ring_speed_deg_s() + 20.0 * np.sin(8 * t), period_s=dt
    )
    wr, wc, ws = tr.ring_speed_rad_s, tr.carrier_speed_rad_s, tr.sun_speed_rad_s
    g = p.gears
    assert np.max(np.abs(ws - K.sun_speed(wr, wc, g.sun_teeth, g.ring_teeth))) < 3e-9 * wr[0]
    ph = K.phase_from_speeds_deg(tr.t_s, wr, wc, tr.phase_deg[0], g.sun_teeth, g.ring_teeth)
    assert np.max(np.abs(ph - tr.phase_deg)) < 1e-3
    assert tr.phase_deg.max() < p.gears.phasing_range_deg - 5.0
    assert np.ptp(tr.phase_deg) > 1.0  # the run does move the phase
    d = sim.data
    wp = float(d.cvel[sim.model.body("planet_0").id][2])
    assert wp == pytest.approx(
        float(
            K.planet_speed(
                float(d.cvel[sim.model.body("carrier").id][2]),
                float(d.cvel[sim.model.body("sun").id][2]),
                g.sun_teeth,
                g.planet_teeth,
            )
        ),
        abs=2e-10 * wr[0],
    )
