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
    model against the eigenvalues of the linear gear set on the belt with the governor
    (35), and the static twist."""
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
        ValueError, match=r"solver\.timestep = 0\.0001: must be <= .* belt\.stiffness = 1e\+06"
    ):
        Simulator(paper(belt__stiffness=1e6))


def test_an_overdamped_belt_mode_is_the_rings_two_real_poles():
    """A belt damper far beyond critical (30 N m s/rad on 1000 N m/rad, zeta ~ 10) leaves
    the ring two real poles, about -c / J and -k / c (J = M_rr - M_rc^2 / M_cc): the mode
    is that pair (omega_n^2 their product, 2 zeta omega_n their sum), not the governor's
    oscillatory pair, and the simulator refuses a step its fast pole cannot take."""
    from evvt_mj import Simulator

    p = paper(belt__stiffness=1e3, belt__damping=30.0)
    m = belt.belt_mode(p)
    M = gearset.ring_carrier_mass_matrix(p)
    J = M[0, 0] - M[0, 1] ** 2 / M[1, 1]
    assert m["zeta"] > 5.0
    assert 2 * m["zeta"] * m["omega_rad_s"] == pytest.approx(30.0 / J + 1e3 / 30.0, rel=0.01)
    assert m["omega_rad_s"] == pytest.approx(math.sqrt(1e3 / J), rel=0.02)
    assert belt.belt_max_timestep(p) == pytest.approx(0.25 / (m["zeta"] * m["omega_rad_s"]))
    with pytest.raises(ValueError, match=r"belt\.damping = 30 N m s/rad .* zeta 10\.4"):
        Simulator(p)
    # underdamped, the same pair is the oscillatory one: |lam| and -Re(lam) / |lam|
    q = paper(belt__stiffness=2e3, belt__damping=0.05)
    lam = np.linalg.eigvals(belt._state_matrix(q))
    top = lam[np.argmax(lam.imag)]
    mq = belt.belt_mode(q)
    assert mq["omega_rad_s"] == pytest.approx(abs(top), rel=1e-12)
    assert mq["zeta"] == pytest.approx(-top.real / abs(top), rel=1e-9)


def test_closed_loop_on_a_belt_drive_without_cam_ripple_is_the_rigid_one():
    """OCC (42) + ff on the Sec. 4 transition, cam profile off.  On a bare sun gear
    (no camshaft) the belt carries only the steady friction, preloaded at the start:
    behind 1e4 N m/rad the cycle-end errors are the rigid drive's within 5e-3 crank deg
    (at dt 5e-5 s: the light ring side's mode on that belt, 5800 rad/s, needs dt <= 8.6e-5).
    The camshaft on the sun adds its inertial reaction on the ring while phasing
    (M_rc dwc/dt, :func:`evvt_mj.physics.gearset.ring_carrier_mass_matrix`: 3.0e-3 kg m^2
    times up to 70 rad/s^2 of carrier acceleration), which twists the belt by about
    0.012 crank deg at 2000 N m/rad, 0.0024 at 1e4, in the timing the sensor sees: the
    errors differ by at most 0.03 and 0.015 crank deg, less on the stiffer belt.  With
    the cam profile on the twist under the cam torque's peaks, 2 (nr/ns) 8.7 N m / k =
    1 crank deg at 2000 N m/rad, dominates: the drivetrain study's subject."""
    import controllers
    from evvt_mj import transition
    from evvt_mj.sim.closedloop import run_closed_loop

    def ends(**kw):
        r = run_closed_loop(
            controllers.make("occ", ff_tau_s=0.0),
            transition(),
            paper(cam__enabled=False, **kw),
            rpm=1500.0,
        )
        assert len(r.cycle_end_error_deg) == 4
        return r.cycle_end_error_deg

    def belt(k):
        return {"belt__stiffness": k, "belt__damping": 0.1}

    bare = {"cam__camshaft_inertia": 0.0, "solver__timestep": 5e-5}  # mode 5800 rad/s
    assert np.max(np.abs(ends(**bare, **belt(1e4)) - ends(**bare))) < 5e-3
    rigid = ends()
    d2, d10 = (np.max(np.abs(ends(**belt(k)) - rigid)) for k in (2e3, 1e4))
    assert d2 < 0.03 and d10 < 0.015 and d10 < d2, (d2, d10)
