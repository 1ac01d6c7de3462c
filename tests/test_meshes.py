"""Gear backlash and mesh stiffness: the model's meshes of each kind, the
analytic expectations of evvt_mj.physics.meshes and .gearset against the compiled model, and the validate
rows (play 2 b / rs, static deflection F / k)."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj import paper
from evvt_mj.mjmodel.build import ModelIndex, build_model
from evvt_mj.physics import gearset
from evvt_mj.physics import meshes as mesh_formulas
from evvt_mj.sim.simulator import Simulator
from evvt_mj.validate import meshes

ELASTIC = dict(gears__mesh_stiffness=1e8, gears__mesh_damping=100.0, solver__timestep=2.5e-6)


def _joint_order(p):
    return ["ring", "carrier", "sun"] + [f"planet_{i}" for i in range(p.gears.n_planets)]


@pytest.mark.parametrize(
    "extra",
    [
        {},
        {"belt__stiffness": 2e3},
        {
            "gears__sun_teeth": 24,
            "gears__ring_teeth": 72,
            "gears__planet_teeth": 24,
            "gears__n_planets": 1,
        },
    ],
)
def test_gear_set_mass_matrix_is_the_models(extra):
    """The hand mass matrix (planets' hinges relative to the carrier, their orbit at
    a = rs + rp, the drive's inertia on a rigid ring) equals MuJoCo's (1e-15 relative)."""
    p = paper(**extra)
    m = build_model(p, teeth=False)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    for j in range(m.nv):
        e, col = np.zeros(m.nv), np.zeros(m.nv)
        e[j] = 1.0
        mujoco.mj_mulM(m, d, col, e)
        full[:, j] = col
    dof = [int(m.jnt_dofadr[m.joint(n).id]) for n in _joint_order(p)]
    got = full[np.ix_(dof, dof)]
    want = gearset.gear_set_mass_matrix(p)
    scale = np.abs(want).max(axis=1, keepdims=True)
    assert np.max(np.abs(got - want) / scale) < 1e-12, (got, want)


def test_mesh_directions_are_the_model_tendons():
    p = paper(gears__n_planets=2, gears__sun_teeth=30, gears__ring_teeth=60, gears__planet_teeth=15)
    m = build_model(p, teeth=False)
    idx = ModelIndex.of(m)
    dof = [int(m.jnt_dofadr[m.joint(n).id]) for n in _joint_order(p)]

    def row(t):  # a fixed tendon's coefficients, from its wraps
        c = np.zeros(m.nv)
        for w in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
            c[m.jnt_dofadr[m.wrap_objid[w]]] += m.wrap_prm[w]
        return c[dof]

    got = [row(t) for pair in idx.mesh_tendon for t in pair]
    for a, b in zip(got, mesh_formulas.mesh_directions(p)):
        assert np.array_equal(a, b)


def test_each_mesh_kind_builds_its_own_constraint():
    b = 1e-4
    rigid = build_model(paper(), teeth=False)
    play = build_model(paper(gears__backlash=b), teeth=False)
    elastic = build_model(paper(gears__backlash=b, **ELASTIC), teeth=False)
    assert rigid.neq == 6 and play.neq == 0 and elastic.neq == 0
    for m in (rigid, play, elastic):
        ids = [t for pair in ModelIndex.of(m).mesh_tendon for t in pair]
        assert len(ids) == 6 and min(ids) >= 0
        if m is play:
            assert np.all(m.tendon_limited[ids]) and np.allclose(
                m.tendon_range[ids], [-b / 2, b / 2]
            )
            assert np.all(m.tendon_stiffness[ids] == 0)
        elif m is elastic:
            assert not np.any(m.tendon_limited[ids])
            assert np.all(m.tendon_stiffness[ids] == 1e8)
            assert np.allclose(m.tendon_lengthspring[ids], [-b / 2, b / 2])
            assert np.all(m.tendon_damping[ids] == 100.0)
        else:
            assert not np.any(m.tendon_limited[ids]) and not np.any(m.tendon_stiffness[ids])


def test_mesh_timestep_is_refused_above_the_fastest_mode():
    """The fastest mode of the paper gear set on 1e8 N/m meshes is 1.27e5 rad/s: a planet
    between its two meshes, the sun (with the camshaft) and the ring nearly ground to it;
    omega dt <= 0.5 gives 3.93e-6 s (a bare sun gear, without the camshaft, joins the
    mode: 1.4e5 rad/s, 3.57e-6 s)."""
    p = paper(gears__mesh_stiffness=1e8)
    dmax = mesh_formulas.mesh_max_timestep(p)
    assert 3.9e-6 < dmax < 4.0e-6
    bare = mesh_formulas.mesh_max_timestep(p.replace(cam__camshaft_inertia=0.0))
    assert 3.5e-6 < bare < 3.6e-6
    g = p.gears
    planet = math.sqrt(2 * 1e8 * g.planet_radius**2 / g.planet_mass_props[1])
    assert planet < 0.5 / dmax < 1.2 * planet  # the planet's mode bounds it from below
    with pytest.raises(
        ValueError,
        match=r"solver\.timestep = 0\.0001: must be <= 3\.93e-06 s "
        r"for gears\.mesh_stiffness = 1e\+08",
    ):
        Simulator(p)
    Simulator(p.replace(solver__timestep=3.9e-6))
    assert mesh_formulas.mesh_max_timestep(paper(gears__backlash=1e-4)) == math.inf


def test_mesh_damping_needs_a_stiffness_and_play_fits_the_pitch():
    with pytest.raises(ValueError, match=r"gears\.mesh_damping = 1\.0: .*mesh_stiffness > 0"):
        paper(gears__mesh_damping=1.0)
    with pytest.raises(ValueError, match=r"gears\.backlash = 0\.00016: .*half the circular pitch"):
        paper(gears__module=1e-4, gears__backlash=1.6e-4)


@pytest.mark.parametrize("kind", ["play", "elastic"])
def test_reset_puts_the_meshes_on_their_loaded_flanks(kind):
    """The reset's held state has each mesh where the cam torque at the start puts it
    (mesh_formulas.mesh_offsets), so a run starts without the sun crossing its play."""
    extra = {"gears__backlash": 1e-4}
    if kind == "elastic":
        extra.update(ELASTIC)
    sim = Simulator(paper(**extra))
    sim.reset(phase_deg=20.0, rpm=1500.0)
    from evvt_mj.physics.camtorque import cam_torque

    load = float(cam_torque(math.degrees(2 * sim.data.qpos[sim.idx.sun_qpos]), sim.params.cam))
    want = mesh_formulas.mesh_offsets(sim.params, load)
    for a, b in sim.idx.mesh_tendon:
        assert sim.data.ten_length[a] == pytest.approx(want[0], rel=1e-9)
        assert sim.data.ten_length[b] == pytest.approx(want[1], rel=1e-9)
    assert sim.phase_deg() == pytest.approx(20.0, abs=1e-12)


@pytest.mark.parametrize(
    "extra", [{}, {"gears__backlash": 1e-4}, ELASTIC, dict(ELASTIC, gears__backlash=1e-4)]
)
def test_tooth_forces_of_every_kind_carry_a_steady_load(extra):
    """Under a steady 1 N m on the sun (the cam reduced to its friction), every mesh
    kind carries F = T / (N rs) at each sun-planet mesh and -F at each planet-ring mesh,
    in the rigid meshes' sign (eqs. (8)-(11) at rest)."""
    p = paper(cam__lobe_amplitude=0.0, cam__preload_torque=0.0, **extra)
    sim = Simulator(p)
    sim.reset(rpm=1500.0)
    sim.run(0.01, command_deg_s=sim.ring_speed_deg_s())
    f = 1.0 / (p.gears.n_planets * p.gears.sun_radius)
    got = sim.tooth_forces()
    assert np.allclose(got[:, 0], f, rtol=1e-4) and np.allclose(got[:, 1], -f, rtol=1e-4), got


def test_backlash_rows_pass():
    rows = meshes.check_backlash()
    assert len(rows) == 3 and all(r.passed for r in rows), [(r.quantity, r.error) for r in rows]


def test_the_play_is_two_meshes_not_one():
    """The rows can fail: the measured dead zone is 2 b / rs, twice one mesh's b / rs."""
    p = paper(gears__backlash=1e-4)
    span = meshes.torque_reversal(p)["span"]
    assert abs(span / (p.gears.backlash / p.gears.sun_radius) - 2.0) < 1e-3


def test_no_play_no_dead_zone():
    """Without play only the rigid meshes' compliance moves the sun: 2.4e-7 cam rad at a
    1 N m reversal, 2.7e-5 of a 0.1 mm play (the dead-zone row's error)."""
    span = meshes.torque_reversal(paper())["span"]
    assert abs(span) < 1e-4 * mesh_formulas.backlash_play(paper(gears__backlash=1e-4))


@pytest.mark.slow
def test_mesh_stiffness_rows_pass():
    rows = meshes.check_mesh_stiffness()
    assert len(rows) == 6 and all(r.passed for r in rows), [(r.quantity, r.error) for r in rows]


def test_elastic_play_health_measures_beyond_the_play():
    """With play the guard's mesh violation is the penetration beyond it, not the play
    itself (half of it, 1e-4 m, each side): the flanks' impacts at the cam torque's
    reversals, which the near-rigid limit lets in by 2.5e-5 m over this run."""
    sim = Simulator(paper(gears__backlash=2e-4))
    sim.reset(rpm=1500.0)
    sim.run(0.1, command_deg_s=sim.ring_speed_deg_s())
    v = sim.health.summary()["max_mesh_violation_m"]
    assert 0.0 < v < 5e-5


def test_elastic_meshes_report_no_constraint_violation():
    """An elastic mesh's deflection is physics, not a violation: the health says None."""
    sim = Simulator(paper(**ELASTIC))
    sim.run(0.005, command_deg_s=sim.ring_speed_deg_s())
    assert sim.health.summary()["max_mesh_violation_m"] is None
    sim.reset()
    assert sim.health.summary()["max_mesh_violation_m"] is None
