"""The belt drive: the gear set's (ring, carrier) mass matrix and the belt's
torsional mode (evvt_mj.physics.belt, .gearset) against the compiled MuJoCo model."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj import paper
from evvt_mj.mjmodel.build import build_model
from evvt_mj.physics import belt, gearset


def _constrained_motions(m, d):
    """Two motions the meshes allow, (ring, carrier) = (1, 0) and (0, 1), crank still:
    the null space of the mesh equalities' Jacobian, i.e. the model's own kinematics."""
    mujoco.mj_forward(m, d)
    rows = [i for i in range(d.nefc) if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY]
    J = d.efc_J.reshape(d.nefc, m.nv)[rows]
    dof = {n: int(m.jnt_dofadr[m.joint(n).id]) for n in ("ring", "carrier", "crank")}
    fixed = list(dof.values())
    free = [i for i in range(m.nv) if i not in fixed]
    V = []
    for r, c in ((1.0, 0.0), (0.0, 1.0)):
        v = np.zeros(m.nv)
        v[dof["ring"]], v[dof["carrier"]] = r, c
        v[free] = np.linalg.lstsq(J[:, free], -J @ v, rcond=None)[0]
        assert np.max(np.abs(J @ v)) < 1e-12
        V.append(v)
    return np.array(V).T


@pytest.mark.parametrize(
    "gears",
    [
        {},
        {
            "gears__sun_teeth": 24,
            "gears__ring_teeth": 72,
            "gears__planet_teeth": 24,
            "gears__n_planets": 1,
        },
    ],
)
def test_ring_carrier_mass_matrix_is_the_models(gears):
    """The hand kinematics (Willis, the planet relation, the planets' orbit) give the
    same 2 x 2 mass matrix as MuJoCo's own on the constrained motions (measured: 1e-16
    relative; the belt model's ring carries no drive inertia)."""
    p = paper(belt__stiffness=2e3, **gears)
    m = build_model(p, teeth=False)
    d = mujoco.MjData(m)
    V = _constrained_motions(m, d)
    MV = np.zeros_like(V)
    for j in range(2):
        mujoco.mj_mulM(m, d, MV[:, j], V[:, j])
    got = V.T @ MV
    want = gearset.ring_carrier_mass_matrix(p)
    assert np.max(np.abs(got / want - 1)) < 1e-9, (got, want)


def test_rigid_drive_has_no_belt_mode():
    p = paper()
    assert belt.belt_mode(p) is None and belt.belt_max_timestep(p) == math.inf
    m = build_model(p, teeth=False)
    assert m.nv == 6 and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "crank") == -1


def test_belt_damping_needs_a_stiffness():
    with pytest.raises(ValueError, match=r"belt\.damping = 1\.0: .*stiffness > 0"):
        paper(belt__damping=1.0)


def test_belt_mode_rows_pass_and_name_their_belt():
    """The belt rows of `evvt validate`: the ring's mode on the belt fitted from the
    model against the two-inertia formula (measured 1.5e-4 / 5.8e-4 in frequency, 1.7e-3
    / 6.5e-3 in damping ratio), and the static twist (3.5e-4)."""
    from evvt_mj.validate import check_belt_mode

    rows = check_belt_mode()
    assert len(rows) == 6 and all(r.passed for r in rows), [(r.quantity, r.error) for r in rows]
    assert all("N m/rad" in r.quantity for r in rows)


def test_belt_mode_sees_a_wrong_inertia():
    """The fitted frequency is the model's, not the formula's: with the ring's drive
    inertia left on the ring (the rigid model's 1000 kg m^2), the formula is 1800x off."""
    p = paper(belt__stiffness=2e3)
    wrong = gearset.ring_carrier_mass_matrix(p, ring_drive=True)
    fit = __import__("evvt_mj.validate", fromlist=["belt_ringdown"]).belt_ringdown(p)
    assert fit["omega_rad_s"] > 100 * math.sqrt(2e3 / wrong[0, 0])


def test_belt_phase_is_against_the_crank_and_starts_at_its_static_twist():
    """Behind a belt the phase the sensor sees is the camshaft against the crank: the
    phaser's angle plus twice the belt's twist; reset() puts the belt at its static twist
    under the mean cam torque, so a held run does not ring (twist stays within 2 % of
    (nr/ns) T_friction / k over 20 ms with the cam profile off)."""
    from evvt_mj import Simulator

    p = paper(
        belt__stiffness=2e3, belt__damping=0.05, cam__lobe_amplitude=0.0, cam__preload_torque=0.0
    )
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=1500.0)
    assert sim.phase_deg() == pytest.approx(20.0, abs=1e-9)
    static = 60 / 30 * p.cam.friction_torque / 2e3
    m = sim.model
    qr, qd = m.jnt_qposadr[m.joint("ring").id], sim.idx.drive_qpos
    tw = []
    with sim.installed():
        for _ in range(40):
            sim.step(10)
            tw.append(sim.data.qpos[qr] - sim.data.qpos[qd])
            assert sim.phase_deg() == pytest.approx(
                sim.phaser_deg() + 2 * math.degrees(tw[-1]), abs=1e-9
            )
    assert np.max(np.abs(np.array(tw) / static - 1)) < 0.02


def test_belt_refuses_a_timestep_its_mode_cannot_take():
    from evvt_mj import Simulator

    with pytest.raises(
        ValueError, match=r"solver\.timestep = 5e-05: must be <= .* belt\.stiffness = 1e\+06"
    ):
        Simulator(paper(belt__stiffness=1e6))


def test_closed_loop_on_a_belt_drive_without_cam_ripple_is_the_rigid_one():
    """OCC (42) + ff on the Sec. 4 transition, cam profile off: behind a belt of 2000 or
    1e4 N m/rad the cycle-end errors are the rigid drive's within 5e-3 crank deg
    (measured 1.3e-3 and 3e-4: the belt carries only the steady friction, preloaded at
    the start).  With the cam profile on they are not (the twist under the cam torque's
    peaks, 2 (nr/ns) 8.7 N m / k = 1 crank deg at 2000 N m/rad, is in the timing the
    sensor sees): the drivetrain study's subject."""
    import controllers
    from evvt_mj import transition
    from evvt_mj.sim.closedloop import run_closed_loop

    runs = [
        run_closed_loop(
            controllers.make("occ", ff_tau_s=0.0),
            transition(),
            paper(cam__enabled=False, **kw),
            rpm=1500.0,
        )
        for kw in (
            {},
            {"belt__stiffness": 2e3, "belt__damping": 0.1},
            {"belt__stiffness": 1e4, "belt__damping": 0.1},
        )
    ]
    rigid = runs[0].cycle_end_error_deg
    assert len(rigid) == 4
    for r in runs[1:]:
        assert np.max(np.abs(r.cycle_end_error_deg - rigid)) < 5e-3
