"""Hand calculations from first principles for the code the MuJoCo model and its
analytic twin share: a shared error moves both sides of a
model-vs-twin row together, so these checks start from the raw numbers instead (tooth
counts, module, density, journal geometry, the printed (33)-(34)).

Each number below is written out from the parameter defaults (evvt_mj/params/groups.py) and the
paper; only the oil's viscosity is taken from :func:`evvt_mj.physics.oil.dynamic_viscosity`,
which tests/test_oil.py holds against the worked numbers of the oil notes.
"""

import math

import numpy as np
import pytest

from evvt_mj.mjmodel.native import cam_torque_c
from evvt_mj.params.groups import CamLoadParams
from evvt_mj.params.presets import paper
from evvt_mj.physics import analytic, oil
from evvt_mj.physics.camtorque import c_arguments, cam_torque
from evvt_mj.sim.simulator import Simulator
from evvt_mj.validate.gearset import _carrier_motion

# -- the gear set of Table 1 by hand ---------------------------------------------------------
MODULE, FACE, RHO = 1.5e-3, 8e-3, 7850.0  # m, m, kg/m^3 (steel)
RS, RP = MODULE * 30 / 2, MODULE * 15 / 2  # pitch radii 22.5 mm, 11.25 mm
A = RS + RP  # centre distance 33.75 mm


def _disc(r, w):
    """Solid steel disc: (mass [kg], axial inertia [kg m^2])."""
    m = RHO * math.pi * r * r * w
    return m, 0.5 * m * r * r


M_SUN, J_SUN = _disc(RS, FACE)  # 0.09988 kg, 2.528e-5 kg m^2
M_PL, J_PL = _disc(RP, FACE)  # 0.02497 kg, 1.580e-6 kg m^2
_, J_PLATE = _disc(RS + 2 * RP, 4e-3)  # carrier plate r 45 mm, 4 mm: 2.023e-4
J_CAM = 4.7e-4  # the camshaft on the sun, cam.camshaft_inertia (estimated below)
# Ring held, carrier at 1 rad/s: the sun and the camshaft turn at k = (60 + 30)/30 = 3 rad/s
# (eq. (7)), each planet spins at 1 - 60/15 = -3 rad/s absolute (eq. (9)) while its
# centre moves at A x 1 m/s.  Kinetic energy x 2 at unit speed:
J_GEARS = 3.0**2 * (J_SUN + J_CAM) + 3 * ((-3.0) ** 2 * J_PL + M_PL * A**2)  # 4.5855e-3


def _annulus(ri, ro, w):
    """Steel annulus: (mass [kg], axial inertia [kg m^2])."""
    m = RHO * math.pi * (ro * ro - ri * ri) * w
    return m, 0.5 * m * (ro * ro + ri * ri)


def test_camshaft_inertia_is_its_estimate_from_the_dimensions():
    """cam.camshaft_inertia's default from the dimensions its docstring gives: a solid
    steel shaft of 26 mm and 0.60 m (2.50 kg, 2.11e-4 kg m^2), 12 lobes as annuli of
    13-19 mm by 14 mm (2.11e-4), 5 journals of 13-16 mm by 20 mm (4.6e-5): 4.68e-4 kg m^2
    and 3.5 kg, rounded to 4.7e-4."""
    shaft, lobe, journal = (
        _disc(0.013, 0.60),
        _annulus(0.013, 0.019, 0.014),
        _annulus(0.013, 0.016, 0.020),
    )
    mass = shaft[0] + 12 * lobe[0] + 5 * journal[0]
    inertia = shaft[1] + 12 * lobe[1] + 5 * journal[1]
    assert mass == pytest.approx(3.5, abs=0.05)
    assert inertia == pytest.approx(4.68e-4, rel=2e-3)
    assert CamLoadParams().camshaft_inertia == J_CAM == pytest.approx(inertia, rel=0.01)


def test_reflected_inertia_by_hand():
    """Jgears of eq. (14) for Table 1's gears and the camshaft on the sun:
    9 (Js + Jcam) + 3 (9 Jp + mp a^2) = 4.5855e-3 kg m^2 (the gears alone 3.5553e-4),
    against the formula."""
    assert J_GEARS == pytest.approx(4.5855e-3, rel=1e-4)
    assert J_GEARS - 9 * J_CAM == pytest.approx(3.5553e-4, rel=1e-4)
    p = paper()
    assert analytic.reflected_inertia(p) == pytest.approx(J_GEARS, rel=1e-12)


def test_paper_motor_solve_by_hand_and_the_models_inertia():
    """(33)-(34) by hand: tau = 0.2 s and the DC gains 45 and -5 with k = 3 give
    B + K^2/R = 3/5 = 0.6 N m s/rad, J = 0.2 x 0.6 = 0.12 kg m^2, K/R = 45 x 0.6 = 27, so
    with K = 0.02 N m/A, R = 7.407e-4 Ohm.  The rotor is J minus the plate and the gears;
    the bearing damping is 0.6 - K^2/R - the oil films reflected to the carrier (each
    film by Petroff, 2 pi mu r^3 L / c, reflected by the square of its speed ratio: pins
    4 = 60/15 per planet, the camshaft nose k = 3, the carrier bearing 1).  And the
    compiled model's carrier inertia (kinetic energy of its own constrained motion) is
    the 0.12 of (33)-(34), not a restatement of the solve."""
    p = paper()
    K = 0.02
    R = K / 27.0
    assert p.motor.resistance == pytest.approx(R, rel=1e-12)
    assert p.motor.rotor_inertia == pytest.approx(0.12 - J_PLATE - J_GEARS, rel=1e-12)
    mu = oil.dynamic_viscosity("5W-20", 25.0)
    b_pin = 2 * math.pi * mu * 4e-3**3 * 8e-3 / 10e-6
    b_nose = 2 * math.pi * mu * 20e-3**3 * 10e-3 / 30e-6
    b_car = 2 * math.pi * mu * 10e-3**3 * 8e-3 / 20e-6
    b_oil = 3 * 4.0**2 * b_pin + 3.0**2 * b_nose + b_car
    assert b_oil / 0.6 == pytest.approx(0.023, abs=5e-4)  # "2.3 % of B" (paper())
    assert p.motor.damping == pytest.approx(0.6 - K * K / R - b_oil, rel=1e-12)
    sim = Simulator(p)
    v = _carrier_motion(sim)
    Mv = np.zeros(sim.model.nv)
    import mujoco

    mujoco.mj_mulM(sim.model, sim.data, Mv, v)
    assert float(v @ Mv) == pytest.approx(0.12, rel=1e-12)
    # the model's dampers at unit carrier speed: the bearings plus the films by hand
    assert float(v @ sim.damping_matrix @ v) == pytest.approx(0.6 - K * K / R, rel=1e-12)


@pytest.mark.parametrize("grade, temp", [("5W-20", 25.0), ("SAE 30", -20.0)])
def test_petroff_one_pin_journal_by_hand(grade, temp):
    """One planet pin: r = 4 mm, L = 8 mm, c = 10 um, b = 2 pi mu r^3 L / c.  At the
    reference oil (mu = 82.85 mPa s, 5W-20 at 25 C): 2 pi x 0.08285 x 6.4e-8 x 8e-3 /
    1e-5 = 2.665e-5 N m s/rad, the value in models/evvt.xml."""
    mu = oil.dynamic_viscosity(grade, temp)
    b = 2 * math.pi * mu * (4e-3) ** 3 * 8e-3 / 10e-6
    films = oil.gear_set_damping(paper(oil__grade=grade, oil__temperature_c=temp).oil)
    assert films["pin"] == pytest.approx(b, rel=1e-12)
    assert films["sun_ring"] == pytest.approx(
        2 * math.pi * mu * 20e-3**3 * 10e-3 / 30e-6, rel=1e-12
    )
    assert films["carrier_ring"] == pytest.approx(
        2 * math.pi * mu * 10e-3**3 * 8e-3 / 20e-6, rel=1e-12
    )
    if grade == "5W-20":
        assert b == pytest.approx(2.665e-5, rel=1e-3)


# -- the cam torque of Fig. 5 by hand --------------------------------------------------------
# Defaults: 4 cylinders, friction 1 N m, A = 2.5 N m, P = 2 N m, events 240 crank deg
# centred at 470 (intake) and 250 (exhaust) + 180 i: intake 110, 290, 470, 650, exhaust
# 70, 250, 430, 610 (mod 720).  An event covers centre +- 120; f = (x - c + 120)/240.
S60 = math.sin(math.radians(60.0))
HAND = [
    # x = 30: intake 110 (f = 1/6), exhaust 70 (f = 1/3), intake 650 (f = 220/240 = 11/12)
    (30.0, 1.0 + (2.5 * S60 + 2.0) + (2.5 * S60 + 2.0) + (2.5 * math.sin(math.radians(330)) - 2.0)),
    # x = 100: intake 110 (f = 110/240), exhaust 70 (f = 150/240)
    (
        100.0,
        1.0 + (2.5 * math.sin(math.radians(165)) + 2.0) + (2.5 * math.sin(math.radians(225)) - 2.0),
    ),
    # x = 0: the four events that cover it cancel in pairs: friction alone
    (0.0, 1.0),
]


@pytest.mark.parametrize("angle, torque", HAND)
def test_cam_torque_by_hand(angle, torque):
    """Fig. 5 at chosen camshaft angles, by hand from the event table above (6.0801 N m
    at 30 deg, -0.1207 at 100 deg, 1 at 0): the Python formula, the C formula the model's
    callback and the twin use, and the cam phase's shift of the events (an advance of
    10 deg moves every event 10 deg earlier in crank angle)."""
    cam = CamLoadParams()
    c, lobes = c_arguments(cam)
    assert float(cam_torque(angle, cam)) == pytest.approx(torque, abs=1e-12)
    assert cam_torque_c(c, lobes, angle) == pytest.approx(torque, abs=1e-12)
    assert float(cam_torque(angle + 720.0, cam)) == pytest.approx(torque, abs=1e-9)
    assert HAND[0][1] == pytest.approx(6.080127, abs=1e-6)
    assert HAND[1][1] == pytest.approx(-0.120719, abs=1e-6)


# -- public helpers no test called -----------------------------------
def test_speed_conversions_by_hand():
    """1500 rpm: the crank turns 1500 x 360 / 60 = 9000 deg/s, an engine cycle (720 deg)
    takes 80 ms, the ring at half crank speed 1500 x 2 pi / 60 / 2 = 78.54 rad/s."""
    from evvt_mj.sim.references import crank_rate_deg_s, cycle_seconds
    from evvt_mj.sim.simulator import rpm_to_ring_speed

    assert crank_rate_deg_s(1500.0) == pytest.approx(9000.0, rel=1e-15)
    assert cycle_seconds(1500.0) == pytest.approx(0.08, rel=1e-15)
    assert rpm_to_ring_speed(1500.0) == pytest.approx(78.53981634, rel=1e-9)


def test_walther_constants_by_hand():
    """ASTM D341 for 5W-20 (KV40 48.8, KV100 8.3 mm^2/s): Z = nu + 0.7 (the correction
    term is below 1e-14 there), y = log10 log10 Z at 313.15 K and 373.15 K, the line
    through both: B = (y40 - y100) / log10(373.15 / 313.15), A = y40 + B log10 313.15."""
    y40 = math.log10(math.log10(48.8 + 0.7))
    y100 = math.log10(math.log10(8.3 + 0.7))
    b = (y40 - y100) / math.log10(373.15 / 313.15)
    a = y40 + b * math.log10(313.15)
    assert oil.walther_constants("5W-20") == pytest.approx((a, b), rel=1e-12)
    assert (a, b) == pytest.approx((8.4053, 3.2761), abs=1e-4)  # values by hand, 4 decimals


def test_bench_voltage_slope_is_the_hold_voltages_slope():
    """The bench drive's limit slope is that of the voltage holding the phase: K + (R/K) b
    per rad/s of ring speed.  Measured on the model: the motor voltage (R I + K w from
    MuJoCo's motor torque) of a held phase at 2000 and 3000 rpm, cam load off, differs
    by the slope x the ring speed difference (measured 1e-7 V relative)."""
    from evvt_mj.params.presets import bench, bench_voltage_slope

    p = bench(cam__enabled=False)
    K, R = p.motor.torque_constant, p.motor.resistance
    volts = []
    for rpm in (2000.0, 3000.0):
        s = Simulator(p)
        s.reset(phase_deg=20.0, rpm=rpm)
        s.run(0.05, command_deg_s=s.ring_speed_deg_s())
        volts.append(R * s.motor_current() + K * s.carrier_speed())
    dw = (3000.0 - 2000.0) * math.pi / 60.0
    assert (volts[1] - volts[0]) / dw == pytest.approx(bench_voltage_slope(p), rel=1e-5)
