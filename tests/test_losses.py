"""Mesh losses (gears.mesh_efficiency): Modelica's LossyGear per mesh in the
carrier frame, built on MuJoCo's tendon dry friction (evvt_mj/mjmodel/csrc/losses.c evvt_mesh_loss()).
The validate rows (motor torque, power balance, stiction) run in tests/test_validate.py;
here the formulas by hand, the model's structure, the tooth forces per mesh, the
timestepping rules and the guards."""

import ast
import math
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from evvt_mj import paper
from evvt_mj.mjmodel import native
from evvt_mj.mjmodel.build import build_model
from evvt_mj.mjmodel.meshloss import LOSS_INVWEIGHT_SCALE, LOSS_PLACEHOLDER_N, mesh_losses
from evvt_mj.physics import losses as loss_formulas
from evvt_mj.physics import meshes
from evvt_mj.sim.health import SimulationError
from evvt_mj.sim.simulator import Simulator
from evvt_mj.validate import losses

ROOT = Path(__file__).resolve().parents[1]


# -- the basic-ratio formulas (evvt_mj.physics.losses), by hand ----------------------------
def test_lossless_carrier_torque_is_k_tcam():
    """eta = 1: Tc = k Tcam, the carrier load of eqs. (13)-(14), either way."""
    p = paper()
    for d in (1.0, -1.0):
        assert loss_formulas.lossy_carrier_torque(p, -1.5, d) == pytest.approx(3.0 * 1.5, rel=1e-15)


def test_lossy_torques_by_hand():
    """eta 0.9 (eta0 0.81), nr/ns = 2, a 1 N m cam load (Ts = -1): advancing, the motor
    drives the train, Tr = (nr/ns) Ts / eta0, Tc = 1 + 2 / 0.81 = 3.4691; retarding, the
    load drives it, Tr = eta0 (nr/ns) Ts, Tc = 1 + 2 x 0.81 = 2.62."""
    p = paper(gears__mesh_efficiency=0.9)
    assert loss_formulas.train_efficiency(p) == pytest.approx(0.81, rel=1e-15)
    assert loss_formulas.lossy_ring_torque(p, -1.0, 1.0) == pytest.approx(-2.0 / 0.81, rel=1e-14)
    assert loss_formulas.lossy_ring_torque(p, -1.0, -1.0) == pytest.approx(-1.62, rel=1e-14)
    assert loss_formulas.lossy_carrier_torque(p, -1.0, 1.0) == pytest.approx(
        1 + 2 / 0.81, rel=1e-14
    )
    assert loss_formulas.lossy_carrier_torque(p, -1.0, -1.0) == pytest.approx(2.62, rel=1e-14)
    # a torque along the rotation on the sun (Ts > 0) drives it when advancing
    assert loss_formulas.sun_drives(1.0, 1.0) and not loss_formulas.sun_drives(-1.0, 1.0)
    with pytest.raises(ValueError, match="direction"):
        loss_formulas.sun_drives(1.0, 0.0)


@pytest.mark.parametrize("ts, ws", [(-1.0, 0.1), (-1.0, -0.1), (2.0, 0.3), (2.0, -0.3)])
def test_loss_is_the_power_the_train_takes_in(ts, ws):
    """The loss of mesh_loss_power is what the external torques put into the train in the
    carrier frame, Ts (w_s - w_c) + Tr (w_r - w_c) (the carrier's torque does no work
    there), with Tr from lossy_ring_torque and w_r - w_c = (w_s - w_c) / rho, rho = -nr/ns:
    the two formulas agree, in all four quadrants."""
    p = paper(gears__mesh_efficiency=0.93)
    g = p.gears
    rho = -g.ring_teeth / g.sun_teeth
    tr = loss_formulas.lossy_ring_torque(p, ts, ws)
    taken = ts * ws + tr * ws / rho
    assert taken > 0
    assert loss_formulas.mesh_loss_power(p, ts, ws) == pytest.approx(taken, rel=1e-13)


# -- the model -----------------------------------------------------------------------------------
def test_lossless_model_has_no_loss_machinery():
    """eta = 1 (the default): no loss tendons, no user sensors, the userdata as before
    (156 entries for 6 dofs), so every existing result stays bit-identical."""
    m = build_model(paper(), teeth=False)
    names = [m.tendon(i).name for i in range(m.ntendon)]
    assert not [n for n in names if n.startswith("loss_")]
    assert not any(m.sensor_type == mujoco.mjtSensor.mjSENS_USER)
    assert m.nuserdata == native.userdata_size(6) == 156
    assert mesh_losses(m, paper()) is None


def test_lossy_model_has_loss_tendons_and_a_sensor_per_mesh():
    """eta < 1: a loss tendon on member A of the sun-planet meshes (the sun's
    rs (th_s - th_c)) and of the planet-ring meshes (the ring's -rr (th_r - th_c)), with a
    placeholder frictionloss and the meshes' stiffness, shared by each kind's meshes (they
    have one friction Jacobian); a tooth_force user sensor per mesh at the acceleration
    stage; the userdata grows by the loss block (5 + 4 per mesh)."""
    p = paper(gears__mesh_efficiency=0.97)
    g = p.gears
    m = build_model(p, teeth=False)
    dof = {n: int(m.jnt_dofadr[m.joint(n).id]) for n in ("sun", "carrier", "ring")}
    for name, want in (
        ("loss_sun", {"sun": g.sun_radius, "carrier": -g.sun_radius}),
        ("loss_ring", {"ring": -g.ring_radius, "carrier": g.ring_radius}),
    ):
        t = m.tendon(name)
        row = losses._fixed_tendon_row(m, name)
        assert {n: row[dof[n]] for n in want} == pytest.approx(want, rel=1e-15)
        assert np.count_nonzero(row) == 2
        assert m.tendon_frictionloss[t.id] == LOSS_PLACEHOLDER_N
        assert m.tendon_solref_fri[t.id][0] == pytest.approx(2 * p.solver.timestep)
    assert sum(m.tendon(i).name.startswith("loss_") for i in range(m.ntendon)) == 2
    for i in range(g.n_planets):
        for kind in ("sun_planet", "planet_ring"):
            s = m.sensor(f"tooth_force_{kind}_{i}")
            assert s.type == mujoco.mjtSensor.mjSENS_USER
            assert s.needstage == mujoco.mjtStage.mjSTAGE_ACC
    assert m.nuserdata == native.userdata_size(6) + 5 + 4 * 2 * g.n_planets


def test_model_options_that_would_drop_the_losses_are_refused():
    p = paper(gears__mesh_efficiency=0.97)
    m = build_model(p, teeth=False)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS)
    with pytest.raises(ValueError, match="mjDSBL_FRICTIONLOSS"):
        mesh_losses(m, p)


def test_a_run_whose_losses_stopped_fails_loudly():
    """Sensors switched off after the build: the tooth forces are no longer read, so the
    friction would silently freeze: the guards raise."""
    sim = Simulator(paper(gears__mesh_efficiency=0.97))
    sim.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    with pytest.raises(SimulationError, match="tooth forces were not read"):
        sim.step(10)


# -- the tooth forces: each mesh loses its own (1 - eta) ------------------------------------------
@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_each_mesh_passes_eta_of_its_drivers_force(direction):
    """Phasing steadily against a sun load L, the teeth carry the driving member's force:
    advancing (the ring drives, carrier frame) the planet-ring mesh carries L / (N rs eta^2)
    and the sun-planet mesh L / (N rs eta) (each mesh passes eta of its driver's force on);
    retarding (the sun drives) the sun-planet mesh carries L / (N rs) and the planet-ring
    mesh eta L / (N rs).  After 1 s the carrier is still settling (the voltage-driven
    carrier's pole, J / (K^2/R) = 0.22 s), and the sun's inertial torque Js dws/dt, the
    camshaft's included, is in its teeth: about 2e-6 relative; bar 1e-5."""
    eta = 0.8
    p = losses.lossy_params(eta, dampers=False)
    g = p.gears
    sim = Simulator(p)
    sim.reset(phase_deg=22.5 - 10 * direction, rpm=1500.0)
    sim.set_cam_torque_extra(1.0)
    wc = sim.ring_speed() + math.radians(10 * direction / (2 * g.k))
    sim.set_voltage(
        losses._voltage(sim, wc, loss_formulas.lossy_carrier_torque(p, -1.0, direction))
    )
    sim.advance(1.0)
    f = np.abs(sim.tooth_forces())
    sun = 1.0 / (g.n_planets * g.sun_radius)
    want = (sun / eta, sun / eta**2) if direction > 0 else (sun, eta * sun)
    assert np.max(np.abs(f / np.array(want) - 1)) < 1e-5, (f, want)


@pytest.mark.parametrize("direction", [1.0, -1.0])
@pytest.mark.parametrize("kind", ["play", pytest.param("elastic", marks=pytest.mark.slow)])
def test_compliant_meshes_lose_as_the_formula_says(kind, direction):
    """Meshes with play (the limit row's force) and elastic ones (the spring and damper,
    with play too) lose as rigid ones: the steady motor torque is the basic-ratio formula's
    and the friction dissipates the LossyGear loss (eta 0.8, both power flows, after 2 s,
    when what is left of the voltage-driven carrier's settling (its pole J / (K^2/R) =
    0.22 s) and of the sun's and camshaft's inertial torque is well inside the bars 5e-5
    and 1e-7).  The elastic case retarding has the sun, a member A,
    drive its mesh: with the spring force of the previous solve its friction fed the
    mesh's mode a step late (a stick-slip cycle); the current one keeps it steady."""
    kw = (
        {"gears__backlash": 1e-4}
        if kind == "play"
        else {"gears__mesh_stiffness": 1e7, "gears__mesh_damping": 20.0, "gears__backlash": 5e-5}
    )
    p = losses.lossy_params(0.8, dampers=False).replace(**kw)
    assert p.gears.mesh_kind == kind
    p = p.replace(solver__timestep=min(p.solver.timestep, meshes.mesh_max_timestep(p)))
    r = losses.steady_phasing(p, 10.0 * direction, settle_s=2.0, window_s=0.05)
    tc = loss_formulas.lossy_carrier_torque(p, r["sun_torque_nm"], direction)
    assert r["motor_torque_nm"] == pytest.approx(tc, rel=5e-5)
    assert r["friction"] == pytest.approx(r["expected"], rel=1e-7)


# -- timestepping -----------------------------------------------------------------------------
def _state(sim):
    d = sim.data
    return np.concatenate([d.qpos, d.qvel, d.userdata])


def test_an_extra_forward_between_steps_changes_nothing():
    """The friction bounds come from the forces of the last solve before the step's
    instant, stored keyed by time: stepping one step at a time (each step followed by the
    simulator's mj_forward, a second solve at that instant) and in one batch give the
    same state bit for bit."""
    p = paper(gears__mesh_efficiency=0.97)
    out = []
    for single in (True, False):
        sim = Simulator(p)
        sim.reset(phase_deg=10.0, rpm=1500.0)
        sim.set_command(sim.ring_speed_deg_s() + 30.0)
        with sim.installed():
            if single:
                for _ in range(400):
                    sim.step(1)
            else:
                sim.step(400)
        out.append(_state(sim))
    assert np.array_equal(out[0], out[1])


def test_constraint_islands_see_the_friction_bounds():
    """With MuJoCo's constraint islands on, the solver reads its own copy of the bounds
    (iefc_frictionloss, made before the control callback); the callback writes both, so the
    run is the islands-off run bit for bit (without the copy's write: 0.06 rad apart)."""
    p = paper(gears__mesh_efficiency=0.97)
    out = []
    for islands in (False, True):
        sim = Simulator(p)
        if islands:
            sim.model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_ISLAND)
        sim.reset(phase_deg=10.0, rpm=1500.0)
        sim.set_command(sim.ring_speed_deg_s() + 30.0)
        sim.step(400)
        assert sim.data.nisland == (1 if islands else 0)
        out.append(_state(sim)[: 2 * sim.model.nv])
    assert np.array_equal(out[0], out[1])


def test_losses_change_the_run_and_are_off_at_eta_1():
    """The losses act (a run at eta 0.97 differs from the lossless one) and a lossless
    simulator next to a lossy one is unaffected by the sensor callback the lossy one sets."""

    def run(eta, other=None):
        sim = Simulator(paper(gears__mesh_efficiency=eta))
        sim.reset(phase_deg=10.0, rpm=1500.0)
        sim.set_command(sim.ring_speed_deg_s() + 30.0)
        if other is None:
            sim.step(400)
        else:
            with other.installed():
                sim.step(400)
        return sim.phase_deg()

    lossy = Simulator(paper(gears__mesh_efficiency=0.97))
    lossless = run(1.0)
    assert run(1.0, other=lossy) == lossless
    assert abs(run(0.97) - lossless) > 1e-3


def test_the_sensor_callback_is_set_only_while_a_lossy_simulator_is_installed():
    """mjcb_sensor belongs to the lossy simulators: a lossless one neither sets it nor
    minds another's; it is cleared when the last lossy one leaves, while the control and
    passive callbacks stay for a lossless one still installed."""
    lossless, lossy = Simulator(paper()), Simulator(paper(gears__mesh_efficiency=0.97))
    with lossless.installed():
        assert mujoco.get_mjcb_sensor() is None and mujoco.get_mjcb_control() is not None
        with lossy.installed():
            assert mujoco.get_mjcb_sensor() is not None
        assert mujoco.get_mjcb_sensor() is None and mujoco.get_mjcb_control() is not None
    assert mujoco.get_mjcb_control() is None


def test_a_foreign_sensor_callback_is_not_overwritten():
    """Another mjcb_sensor in the process: a lossy simulator refuses to install (a
    lossless one does not need it and runs)."""
    import ctypes

    foreign = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int)(
        lambda m, d, stage: None
    )
    mujoco.set_mjcb_sensor(foreign)
    try:
        with pytest.raises(native.CallbackConflict, match="mjcb_sensor"):
            Simulator(paper(gears__mesh_efficiency=0.97))
        Simulator(paper()).step(10)
    finally:
        mujoco.set_mjcb_sensor(None)


# -- stiction ---------------------------------------------------------------------------------------
def test_the_creep_row_would_see_a_lossless_model():
    """The stiction rows can fail: the load that a lossy mesh holds (90 % of the way to
    its retarding edge, eta 0.8) runs a lossless model away (measured 106 crank deg/s over
    the creep row's window; the lossy model creeps 7.2e-5)."""
    p8 = losses.lossy_params(0.8, dampers=False)
    tc = p8.gears.k * losses.LOAD_NM
    load = 1.0 + 0.9 * (losses.breakaway_formula(p8, tc, -1.0) - 1.0)
    sim = losses._held(losses.lossy_params(1.0, dampers=False), load, 1500.0, tc)
    sim.advance(0.1)
    ph0 = sim.phase_deg()
    sim.advance(0.1)
    assert abs(sim.phase_deg() - ph0) / 0.1 > 10.0


# -- the build: MuJoCo's headers ----------------------------------------------------------------------
def test_extension_refuses_other_mujoco_headers(monkeypatch):
    """An extension compiled against another MuJoCo's headers (mjData's layout) is refused
    at import with what to do."""
    monkeypatch.setattr(mujoco, "mj_version", lambda: 4000999)
    with pytest.raises(
        ImportError, match=r"headers of MuJoCo 4\.0\.1 but mujoco 4\.0\.999 .*reinstall"
    ):
        native._load()


def test_setup_finds_the_headers_without_importing_mujoco():
    """setup.py's mujoco_include() locates include/mujoco/mujoco.h through the import
    system's spec only: mujoco is not imported (a build need not load its library)."""
    tree = ast.parse((ROOT / "setup.py").read_text())
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "mujoco_include")
    code = (
        "import importlib.util, sys\nfrom pathlib import Path\n"
        + ast.unparse(fn)
        + "\ninc = mujoco_include()\nprint(inc)\nassert 'mujoco' not in sys.modules\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert (Path(out.stdout.strip()) / "mujoco" / "mujoco.h").is_file()


def test_loss_rows_are_stiffened():
    """The compiled lossy model's loss tendons have their invweight0 scaled (a stiffer
    friction impedance than MJCF allows: the held phase creeps 100x less), and so have the
    mesh tendons (every model's: a stiffer mesh row, build.MESH_INVWEIGHT_SCALE); the
    exported XML stays MuJoCo's own."""
    from evvt_mj.mjmodel.build import MESH_INVWEIGHT_SCALE, build_spec

    p = paper(gears__mesh_efficiency=0.97)
    plain = build_spec(p, teeth=False).compile()
    m = build_model(p, teeth=False)
    for name in ("loss_sun", "loss_ring"):
        t = m.tendon(name).id
        assert m.tendon_invweight0[t] == plain.tendon_invweight0[t] * LOSS_INVWEIGHT_SCALE
    mesh = [i for i in range(m.ntendon) if m.tendon(i).name.startswith("mesh_")]
    assert len(mesh) == 2 * p.gears.n_planets
    assert np.array_equal(
        m.tendon_invweight0[mesh], plain.tendon_invweight0[mesh] * MESH_INVWEIGHT_SCALE
    )
    other = [i for i in range(m.ntendon) if not m.tendon(i).name.startswith(("loss_", "mesh_"))]
    assert other and np.array_equal(m.tendon_invweight0[other], plain.tendon_invweight0[other])
