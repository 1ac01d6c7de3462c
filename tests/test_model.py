"""Model file and builder: loads on its own, the builder edits it faithfully, export."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj.mjmodel.build import build_model, build_spec, export_model, model_path
from evvt_mj.params.presets import paper


def test_xml_loads_on_its_own_and_steps_without_warnings():
    m = mujoco.MjModel.from_xml_path(str(model_path()))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    rng = np.random.default_rng(0)
    for _ in range(200):
        d.ctrl[:] = m.key_ctrl[0] * (1 + 0.01 * rng.standard_normal(m.nu))
        mujoco.mj_step(m, d, nstep=10)
    assert not any(w.number for w in d.warning)
    names = [m.body(i).name for i in range(m.nbody)]
    assert {"ring", "carrier", "sun"} <= set(names)
    assert sum(n.startswith("planet") for n in names) == 3
    # keyframe is a consistent held state at 22.5 crank deg
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    assert 2 * math.degrees(d.sensor("phase").data[0]) == pytest.approx(22.5, abs=1e-3)


def test_builder_matches_the_xml_for_the_paper_preset():
    a = mujoco.MjModel.from_xml_path(str(model_path()))
    b = build_model(paper(), teeth=False)
    for attr in ("nbody", "njnt", "neq", "ntendon", "nu", "nsensor"):
        assert getattr(a, attr) == getattr(b, attr), attr
    for attr in (
        "body_mass",
        "body_inertia",
        "dof_armature",
        "dof_damping",
        "tendon_damping",
        "eq_solref",
        "actuator_gainprm",
        "body_pos",
        "body_quat",
        "qpos0",
        "key_qpos",
        "wrap_prm",
    ):
        np.testing.assert_allclose(
            getattr(a, attr), getattr(b, attr), rtol=5e-3, atol=1e-8, err_msg=attr
        )
    assert a.opt.timestep == b.opt.timestep


@pytest.mark.parametrize(
    "kw",
    [
        dict(),
        dict(gears__sun_teeth=24, gears__ring_teeth=72, gears__planet_teeth=24),
        dict(gears__n_planets=1),
        dict(gears__n_planets=5),
    ],
)
def test_initial_configuration_is_home_clear_of_the_stops(kw):
    """qpos0 = the home keyframe at mid-range phase, with every mesh at zero offset; the
    joint refs and turned body frames leave the pose of a joint value unchanged."""
    p = paper(**kw)
    m = build_model(p, teeth=False)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(m.qpos0, m.key_qpos[0], atol=1e-12)
    assert 2 * math.degrees(d.sensor("phase").data[0]) == pytest.approx(
        p.gears.phasing_range_deg / 2, abs=1e-9
    )
    np.testing.assert_allclose(
        d.ten_length[[m.tendon(f"mesh_sun_planet_{i}").id for i in range(p.gears.n_planets)]],
        0,
        atol=1e-12,
    )
    # the same joint values give the same world poses as a model without refs
    spec = build_spec(p, teeth=False)
    for j in spec.joints:
        j.ref = 0.0
        spec.body(j.name).quat = [1.0, 0.0, 0.0, 0.0]
    plain = spec.compile()
    dp = mujoco.MjData(plain)
    q = np.random.default_rng(1).uniform(-3, 3, m.nq)
    d.qpos[:], dp.qpos[:] = q, q
    mujoco.mj_kinematics(m, d)
    mujoco.mj_kinematics(plain, dp)
    np.testing.assert_allclose(d.xpos, dp.xpos, atol=1e-12)
    np.testing.assert_allclose(d.xmat, dp.xmat, atol=1e-12)


@pytest.mark.parametrize(
    "kw",
    [
        dict(),
        dict(gears__sun_teeth=24, gears__ring_teeth=72, gears__planet_teeth=24),
        dict(gears__n_planets=1),
        dict(gears__n_planets=5),
    ],
)
def test_any_planet_count_and_teeth(kw):
    p = paper(**kw)
    m = build_model(p)
    g = p.gears
    assert m.neq == 2 * g.n_planets
    teeth = [m.geom(i).name for i in range(m.ngeom) if "tooth" in m.geom(i).name]
    assert len(teeth) == g.sun_teeth + g.ring_teeth + g.n_planets * g.planet_teeth
    pl = m.body("planet_0")
    assert np.linalg.norm(m.body_pos[pl.id]) == pytest.approx(g.centre_distance)


def test_export_roundtrip(tmp_path):
    out = export_model(
        tmp_path / "sub" / "evvt_24.xml",
        paper(gears__sun_teeth=24, gears__ring_teeth=72, gears__planet_teeth=24),
    )
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.neq == 6
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["evvt_24.xml"]


def test_bad_params_build_nothing(tmp_path):
    with pytest.raises(ValueError, match="gears.ring_teeth"):
        export_model(tmp_path / "x.xml", paper(gears__ring_teeth=61))
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("kw", [{}, {"gears__n_planets": 5}])
def test_contact_and_island_disabled_since_nothing_collides(kw):
    """The model disables MuJoCo's collision stage and island discovery (speed): right
    only while no geom can collide (every contype and conaffinity 0, teeth included) and
    one island would hold every dof anyway (the meshes couple all shafts)."""
    m = build_model(paper(**kw), teeth=True)
    bits = mujoco.mjtDisableBit
    assert m.opt.disableflags & int(bits.mjDSBL_CONTACT)
    assert m.opt.disableflags & int(bits.mjDSBL_ISLAND)
    assert m.ngeom > 50 and not m.geom_contype.any() and not m.geom_conaffinity.any()
    assert m.npair == 0
    m.opt.disableflags &= ~(int(bits.mjDSBL_CONTACT) | int(bits.mjDSBL_ISLAND))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    assert d.ncon == 0 and d.nisland == 1 and d.island_nv[0] == m.nv
