"""Parameter validation: a bad value names the field, the value and the rule."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evvt_mj.params.groups import (
    CamLoadParams,
    EVVTParams,
    GearParams,
    MotorParams,
    OilParams,
    SolverParams,
)
from evvt_mj.params.presets import BENCH_INERTIA, bench, paper
from evvt_mj.physics import analytic
from evvt_mj.physics.analytic import total_inertia


@pytest.mark.parametrize(
    "kw, field, rule",
    [
        (dict(ring_teeth=59), "gears.ring_teeth", "nr = ns + 2 np"),
        (dict(n_planets=4), "gears.n_planets", "(ns + nr) / N integer"),
        (dict(n_planets=9), "gears.n_planets", "overlap"),
        (dict(module=-1.0), "gears.module", "in [0.0001, 0.1] m"),
        (dict(sun_teeth=2.5), "gears.sun_teeth", "integer"),
    ],
)
def test_gear_errors(kw, field, rule):
    with pytest.raises(ValueError) as e:
        GearParams(**kw)
    msg = str(e.value)
    assert msg.startswith(field) and rule in msg and repr(list(kw.values())[0]) in msg


@pytest.mark.parametrize(
    "cls, kw, field",
    [
        (MotorParams, dict(resistance=0.0), "motor.resistance"),
        (MotorParams, dict(rotor_inertia=-1.0), "motor.rotor_inertia"),
        (SolverParams, dict(timestep=0.0), "solver.timestep"),
        (SolverParams, dict(timestep=math.nan), "solver.timestep"),
        (OilParams, dict(grade="SAE 99"), "oil.grade"),
        (CamLoadParams, dict(lobe_duration_deg=800.0), "cam.lobe_duration_deg"),
    ],
)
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
    from evvt_mj.physics.analytic import mechanical_damping, reflected_damping

    p = paper(oil__grade=grade, oil__temperature_c=temp)
    assert p == paper().replace(oil__grade=grade, oil__temperature_c=temp)
    assert p.motor == paper().motor
    ref = paper()
    K, R = ref.motor.torque_constant, ref.motor.resistance
    assert mechanical_damping(ref) + K * K / R == pytest.approx(0.6, rel=1e-12)  # (33)-(34)
    extra = reflected_damping(p) - reflected_damping(ref)
    assert mechanical_damping(p) + K * K / R == pytest.approx(0.6 + extra, rel=1e-12)
    assert (extra > 0) == (temp < 25.0)


def test_paper_preset_error_names_what_exceeds():
    with pytest.raises(ValueError, match=r"^paper preset: gears, cam: .* exceed the J = 0.12"):
        paper(gears__module=0.01)  # 10 mm gears: 1.1 kg m^2 of their own
    # a camshaft of 0.014 kg m^2 is 0.126 kg m^2 at the carrier (k^2 = 9)
    with pytest.raises(ValueError, match=r"cam.camshaft_inertia.* 0.1266 kg m\^2, exceed"):
        paper(cam__camshaft_inertia=0.014)


def test_the_camshaft_takes_its_share_of_j_and_the_rotor_the_rest():
    """J = 0.12 kg m^2 of (33)-(34) holds with any camshaft; the camshaft's share is
    k^2 Jcam (eq. (7)), the rotor's what is left; the bench's J of (16) is held too."""
    base, bare = paper(), paper(cam__camshaft_inertia=0.0)
    assert total_inertia(base) == pytest.approx(0.12, rel=1e-12)
    assert total_inertia(bare) == pytest.approx(0.12, rel=1e-12)
    share = bare.motor.rotor_inertia - base.motor.rotor_inertia
    assert share == pytest.approx(9 * base.cam.camshaft_inertia, rel=1e-12)
    assert total_inertia(bench()) == pytest.approx(BENCH_INERTIA, rel=1e-12)
    assert total_inertia(paper(cam__enabled=False)) == pytest.approx(0.12, rel=1e-12)
    assert paper(cam__enabled=False).motor.rotor_inertia == base.motor.rotor_inertia


# -- types and bounds, checked when a group is made -------------------------------
from dataclasses import fields  # noqa: E402

import numpy as np  # noqa: E402

from evvt_mj.params.fields import field_bounds  # noqa: E402
from evvt_mj.params.groups import _GROUPS  # noqa: E402
from evvt_mj.params.presets import PAPER_SOLVED, bench_voltage_slope  # noqa: E402

ALL_FIELDS = [(g, cls, f) for g, cls in _GROUPS.items() for f in fields(cls)]
BOUNDED = [(g, cls, f) for g, cls, f in ALL_FIELDS if field_bounds(f) is not None]


def test_a_bool_field_takes_a_bool_only():
    with pytest.raises(ValueError, match=r"^cam\.enabled = 'false': must be true or false"):
        paper(cam__enabled="false")
    with pytest.raises(ValueError, match=r"^governor\.anti_windup = 1: must be true or false"):
        paper(governor__anti_windup=1)
    assert paper(cam__enabled=np.bool_(False)).cam.enabled is False


@pytest.mark.parametrize("g, cls, f", ALL_FIELDS, ids=[f"{g}.{f.name}" for g, _, f in ALL_FIELDS])
def test_numpy_scalars_are_taken_as_python_values(g, cls, f):
    """A numpy integer or float is accepted where a Python int or float is, and stored
    as the Python type (so reports, JSON and TOML see plain values)."""
    v = getattr(cls(), f.name)
    to_numpy = {"int": np.int64, "float": np.float64, "bool": np.bool_}.get(f.type)
    if to_numpy is None:
        return  # str: no numpy form
    made = cls(**{f.name: to_numpy(v)})
    got = getattr(made, f.name)
    assert type(got) is type(v) and got == v and made == cls()


def test_the_issue_examples():
    p = paper(gears__n_planets=np.int64(3), engine__rpm=np.float32(1500.0))
    assert p == paper() and type(p.gears.n_planets) is int and type(p.engine.rpm) is float
    with pytest.raises(ValueError, match=r"^gears\.module = 1e-300: .*in \[0\.0001, 0\.1\] m"):
        paper(gears__module=1e-300)
    with pytest.raises(ValueError, match=r"^solver\.timestep = 1e-12: .*in \[1e-06, 0\.005\] s"):
        paper(solver__timestep=1e-12)


@pytest.mark.parametrize("g, cls, f", ALL_FIELDS, ids=[f"{g}.{f.name}" for g, _, f in ALL_FIELDS])
def test_wrong_types_are_refused_naming_the_field(g, cls, f):
    bad = [True, np.bool_(True), "1"] if f.type in ("int", "float") else [1, "x"]
    if f.type == "int":
        bad.append(1.0)
    if f.type == "str":
        bad = [1, True]
    for v in bad:
        with pytest.raises(ValueError) as e:
            cls(**{f.name: v})
        assert str(e.value).startswith(f"{g}.{f.name} = {v!r}: must be "), str(e.value)


@pytest.mark.parametrize("v", [math.nan, math.inf, -math.inf])
def test_every_float_field_must_be_finite(v):
    for g, cls, f in ALL_FIELDS:
        if f.type == "float":
            with pytest.raises(ValueError, match=rf"^{g}\.{f.name} = .*must be a finite number"):
                cls(**{f.name: v})


def _outside(data, b, kind):
    side = data.draw(st.sampled_from([s for s in ("lo", "hi") if getattr(b, s) is not None]))
    edge, is_open = (b.lo, b.lo_open) if side == "lo" else (b.hi, b.hi_open)
    if kind == "int":
        step = data.draw(st.integers(1, 10**6))
        return int(edge) - step if side == "lo" else int(edge) + step
    if side == "lo":
        return data.draw(
            st.floats(
                max_value=edge, exclude_max=not is_open, allow_nan=False, allow_infinity=False
            )
        )
    return data.draw(
        st.floats(min_value=edge, exclude_min=not is_open, allow_nan=False, allow_infinity=False)
    )


@settings(max_examples=200)
@given(data=st.data())
def test_a_value_beyond_a_bound_is_refused_naming_the_field_and_the_bound(data):
    g, cls, f = data.draw(st.sampled_from(BOUNDED), label="field")
    b = field_bounds(f)
    v = _outside(data, b, f.type)
    with pytest.raises(ValueError) as e:
        cls(**{f.name: v})
    msg = str(e.value)
    assert msg.startswith(f"{g}.{f.name} = {v!r}: must be ") and b.text() in msg, msg


@settings(max_examples=200)
@given(data=st.data())
def test_a_value_within_the_bounds_passes_the_bound_rule(data):
    """Inside its bounds a value is accepted, or refused by a rule across fields (the
    assembly condition, the body inertia floor, ...), never by its own bounds."""
    g, cls, f = data.draw(st.sampled_from(BOUNDED), label="field")
    b = field_bounds(f)
    if f.type == "int":
        v = data.draw(st.integers(int(b.lo), int(b.hi) if b.hi is not None else int(b.lo) + 1000))
    else:
        v = data.draw(
            st.floats(
                b.lo,
                b.hi,
                exclude_min=b.lo_open,
                exclude_max=b.hi_open,
                allow_nan=False,
                allow_infinity=False,
                allow_subnormal=False,
            )
        )
    try:
        made = cls(**{f.name: v})
    except ValueError as e:
        assert b.rule(f.type) not in str(e), str(e)
    else:
        assert getattr(made, f.name) == v


def test_the_presets_and_the_example_sweeps_are_within_the_bounds():
    """The bounds refuse nothing the presets, the envelopes or the example sweeps use."""
    from pathlib import Path

    from evvt_mj.params.presets import ENVELOPES
    from evvt_mj.sweep.spec import load_spec

    for make in (paper, bench):
        for region in ENVELOPES["paper"] + ENVELOPES["bench"]:
            for rpm in region["rpm"]:
                for t in region["temperature_c"]:
                    make(engine__rpm=rpm, oil__temperature_c=t)
    from evvt_mj.sim.runs import RUN_OPTIONS, setup_run
    from evvt_mj.sweep.runs import _table

    specs = sorted(Path(__file__).parent.parent.glob("examples/sweeps/*.toml"))
    assert len(specs) >= 2
    for path in specs:
        for r in load_spec(path).runs():  # every run's parameters, as run_one
            spec = r.resolved
            options = {RUN_OPTIONS[k][0]: v for k, v in spec.get("run", {}).items()}
            s = setup_run(options, spec.get("preset"), table=_table(spec.get("params", {})))
            s.params.replace(
                **{
                    f"{k.replace('.', '__')}": getattr(
                        getattr(s.params, k.split(".")[0]), k.split(".")[1]
                    )
                    * v
                    for k, v in (spec.get("scale") or {}).items()
                }
            )


@settings(max_examples=15)
@given(
    module=st.floats(1e-4, 4e-3),
    face=st.floats(1e-4, 0.02),
    density=st.floats(100, 25000),
    ns=st.integers(4, 40),
    np_=st.integers(4, 30),
)
def test_a_gear_set_the_checks_accept_compiles_in_mujoco(module, face, density, ns, np_):
    """What the gear checks accept, MuJoCo's compiler accepts (it refuses bodies of mass
    or inertia below 1e-15; the checks keep 1e-12)."""
    from evvt_mj.mjmodel.build import build_model
    from evvt_mj.params.groups import EVVTParams

    try:
        g = GearParams(
            module=module,
            face_width=face,
            density=density,
            sun_teeth=ns,
            planet_teeth=np_,
            ring_teeth=ns + 2 * np_,
            n_planets=1,
        )
    except ValueError as e:
        assert str(e).startswith("gears.")
        return
    build_model(EVVTParams(gears=g), teeth=False)


def test_the_body_inertia_floor_names_the_gear_size():
    with pytest.raises(
        ValueError,
        match=r"^gears\.module = 0\.0002: .*planet's mass or inertia"
        r" is .* below 1e-12",
    ):
        GearParams(
            module=2e-4,
            density=100.0,
            face_width=1e-4,
            sun_teeth=40,
            planet_teeth=4,
            ring_teeth=48,
            n_planets=1,
        )


# -- fields a preset solves --------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(PAPER_SOLVED))
def test_paper_refuses_an_override_of_a_field_it_solves(name):
    with pytest.raises(ValueError) as e:
        paper(**{f"motor__{name}": 0.5})
    msg = str(e.value)
    assert msg.startswith(f"paper preset: motor.{name} = 0.5: solved by the preset from ")
    assert f"paper().replace(motor__{name}=0.5)" in msg
    assert getattr(paper().replace(**{f"motor__{name}": 0.5}).motor, name) == 0.5  # the way out


def test_paper_honours_a_resistance_and_solves_the_torque_constant():
    """(33) fixes Ks / Rm = 27 N m/V only: a given Rm gives Ks = 27 Rm, and (33)-(34)
    hold as they do with the default motor."""
    p = paper(motor__resistance=5e-4)
    K, R = p.motor.torque_constant, p.motor.resistance
    assert R == 5e-4 and K == pytest.approx(27 * 5e-4, rel=1e-12)
    assert analytic.total_inertia(p) == pytest.approx(0.12, rel=1e-12)
    assert analytic.mechanical_damping(p) + K * K / R == pytest.approx(0.6, rel=1e-12)
    with pytest.raises(
        ValueError,
        match=r"^paper preset: motor\.resistance = .* and motor\."
        r"torque_constant = .*give only one",
    ):
        paper(motor__resistance=5e-4, motor__torque_constant=0.01)
    with pytest.raises(ValueError, match=r"^paper preset: motor = MotorParams"):
        paper(motor=MotorParams())


def test_bench_resolves_its_voltage_slope_around_motor_overrides():
    p = bench(motor__damping=0.06)
    assert p.motor.damping == 0.06 and p.motor.voltage_limit_slope == bench_voltage_slope(p)
    assert p.motor.voltage_limit_slope != bench().motor.voltage_limit_slope
    q = bench(motor__damping=0.06, motor__voltage_limit_slope=0.0)  # given: as written
    assert q.motor.voltage_limit_slope == 0.0
    assert bench(motor__rotor_inertia=0.2).motor.rotor_inertia == 0.2  # fitted: as written


def test_as_dict_is_dataclasses_asdict():
    """EVVTParams.as_dict reads the fields of its groups one by one (a run's meta) and is
    dataclasses.asdict of them: the same keys in the same order, the same values, new
    dicts each time."""
    import dataclasses

    from evvt_mj.params.presets import PRESETS

    for make in PRESETS.values():
        for p in (make(), make().replace(belt__stiffness=2e3, gears__backlash=1e-5)):
            a, b = p.as_dict(), dataclasses.asdict(p)
            assert a == b and list(a) == list(b)
            assert all(list(a[g]) == list(b[g]) for g in a)
            assert p.as_dict() is not a and p.as_dict()["gears"] is not a["gears"]
