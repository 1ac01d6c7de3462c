"""Parameter validation: a bad value names the field, the value and the rule."""
import math

import pytest
from hypothesis import given, settings, strategies as st

from evvt_mj import analytic
from evvt_mj.params import (CamLoadParams, EVVTParams, GearParams, MotorParams, OilParams,
                            SolverParams)
from evvt_mj.presets import paper


@pytest.mark.parametrize("kw, field, rule", [
    (dict(ring_teeth=59), "gears.ring_teeth", "nr = ns + 2 np"),
    (dict(n_planets=4), "gears.n_planets", "(ns + nr) / N integer"),
    (dict(n_planets=9), "gears.n_planets", "overlap"),
    (dict(module=-1.0), "gears.module", "> 0"),
    (dict(sun_teeth=2.5), "gears.sun_teeth", "integer"),
])
def test_gear_errors(kw, field, rule):
    with pytest.raises(ValueError) as e:
        GearParams(**kw)
    msg = str(e.value)
    assert msg.startswith(field) and rule in msg and repr(list(kw.values())[0]) in msg


@pytest.mark.parametrize("cls, kw, field", [
    (MotorParams, dict(resistance=0.0), "motor.resistance"),
    (MotorParams, dict(rotor_inertia=-1.0), "motor.rotor_inertia"),
    (SolverParams, dict(timestep=0.0), "solver.timestep"),
    (SolverParams, dict(timestep=math.nan), "solver.timestep"),
    (OilParams, dict(grade="SAE 99"), "oil.grade"),
    (CamLoadParams, dict(lobe_duration_deg=800.0), "cam.lobe_duration_deg"),
])
def test_other_errors(cls, kw, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        cls(**kw)


def test_replace_names_unknown_fields():
    with pytest.raises(ValueError, match=r"gears\.teeth: unknown field"):
        paper().replace(gears__teeth=3)
    with pytest.raises(ValueError, match=r"params\.gear: unknown parameter group"):
        paper().replace(gear__sun_teeth=3)


# The paper preset's solve (J = 0.12, B + Ks Km / Rm = 0.6, Ks/Rm = 27 from (33)-(34)) is
# checked by hand and on the compiled model's mass and damping matrices in
# tests/test_handcalc.py (asserting total_inertia == 0.12 right after the solve that
# makes it so could not fail).


@settings(max_examples=30, deadline=None)
@given(ns=st.integers(8, 60), np_=st.integers(8, 40), n=st.integers(1, 6))
def test_assembly_rules_hold_for_every_valid_gear_set(ns, np_, n):
    nr = ns + 2 * np_
    try:
        g = GearParams(sun_teeth=ns, ring_teeth=nr, planet_teeth=np_, n_planets=n)
    except ValueError as e:
        assert "gears." in str(e)
        return
    assert (ns + nr) % n == 0
    assert g.ring_radius == pytest.approx(g.sun_radius + 2 * g.planet_radius)


def test_groups_are_type_checked():
    with pytest.raises(ValueError, match=r"params\.gears"):
        EVVTParams(gears=MotorParams())


@pytest.mark.parametrize("grade, temp", [("5W-20", -20.0), ("5W-20", 110.0), ("SAE 30", -20.0)])
def test_paper_preset_applies_oil_on_top_as_a_file_does(grade, temp):
    """Oil overrides act on the paper preset (they used to be cancelled by the motor
    solve, and cold oil failed it): the same parameters as the preset with the oil
    replaced, which is what a parameter file gives."""
    from evvt_mj.analytic import mechanical_damping, reflected_damping
    p = paper(oil__grade=grade, oil__temperature_c=temp)
    assert p == paper().replace(oil__grade=grade, oil__temperature_c=temp)
    assert p.motor == paper().motor
    ref = paper()
    K, R = ref.motor.torque_constant, ref.motor.resistance
    assert mechanical_damping(ref) + K * K / R == pytest.approx(0.6, rel=1e-12)   # (33)-(34)
    extra = reflected_damping(p) - reflected_damping(ref)
    assert mechanical_damping(p) + K * K / R == pytest.approx(0.6 + extra, rel=1e-12)
    assert (extra > 0) == (temp < 25.0)


def test_paper_preset_error_names_what_exceeds():
    with pytest.raises(ValueError, match=r"^paper preset: gears: .* exceed the J = 0.12"):
        paper(gears__density=7850.0 * 500)
