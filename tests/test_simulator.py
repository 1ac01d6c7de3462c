"""Simulator core: reset, hold, callbacks lifecycle, two simulators, records."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj.mjmodel import native
from evvt_mj.params.presets import paper
from evvt_mj.physics.camtorque import cam_torque_mean, step_interval
from evvt_mj.sim.simulator import Simulator
from evvt_mj.sim.trajectory import COLUMNS, Trajectory


@pytest.fixture(scope="module")
def sim():
    return Simulator()


def test_reset_holds_phase_without_cam(sim):
    s = Simulator(paper(cam__enabled=False))
    s.reset(phase_deg=12.0, rpm=2000.0)
    tr = s.run(0.5, command_deg_s=s.ring_speed_deg_s())
    assert np.max(np.abs(tr.phase_deg - 12.0)) < 1e-6
    assert tr.ring_speed_rad_s[0] == pytest.approx(2000 * math.pi / 60)


def test_reset_validates(sim):
    with pytest.raises(ValueError, match="phase_deg = 50.0"):
        sim.reset(phase_deg=50.0)
    with pytest.raises(ValueError, match="rpm"):
        sim.reset(rpm=-1.0)


def test_end_stops_hold_the_range():
    s = Simulator()
    s.reset(phase_deg=40.0)
    tr = s.run(0.5, command_deg_s=s.ring_speed_deg_s() + 60.0)
    assert tr.phase_deg.max() < 45.05
    s.reset(phase_deg=5.0)
    tr = s.run(0.5, command_deg_s=s.ring_speed_deg_s() - 60.0)
    assert tr.phase_deg.min() > -0.05


def test_callbacks_removed_after_run_even_on_error(sim):
    sim.reset()
    sim.run(0.01, command_deg_s=sim.ring_speed_deg_s())
    assert mujoco.get_mjcb_control() is None and mujoco.get_mjcb_passive() is None
    assert native.registered_count() == 0
    with pytest.raises(ZeroDivisionError):
        sim.run(0.01, command_deg_s=lambda t, s: 1 / 0)
    assert mujoco.get_mjcb_control() is None and native.registered_count() == 0


def test_two_simulators_interleaved_do_not_interfere():
    a, b = Simulator(), Simulator(paper(cam__enabled=False))
    ref_a, ref_b = Simulator(), Simulator(paper(cam__enabled=False))
    for s in (a, b, ref_a, ref_b):
        s.reset(phase_deg=10.0)
    ra = ref_a.run(0.2, command_deg_s=ref_a.ring_speed_deg_s() + 20)
    rb = ref_b.run(0.2, command_deg_s=ref_b.ring_speed_deg_s() - 5)
    with a.installed(), b.installed():
        assert native.registered_count() == 2
        a.set_command(a.ring_speed_deg_s() + 20)
        b.set_command(b.ring_speed_deg_s() - 5)
        k = a.steps_in(0.005)  # 40 x 5 ms = the reference runs' 0.2 s
        for _ in range(40):
            a.step(k)
            b.step(k)
    assert a.phase_deg() == pytest.approx(ra.phase_deg[-1], abs=1e-9)
    assert b.phase_deg() == pytest.approx(rb.phase_deg[-1], abs=1e-9)


def test_foreign_callback_is_refused(sim):
    def mine(m, d):
        pass

    mujoco.set_mjcb_passive(mine)
    try:
        with pytest.raises(native.CallbackConflict, match="mjcb_passive"):
            sim.run(0.01, command_deg_s=0.0)
    finally:
        mujoco.set_mjcb_passive(None)


def test_cam_torque_recorded_matches_profile(sim):
    """The recorded cam torque is the profile's mean over one step's sweep (the sun's
    half-step speed qvel x dt) centred on the camshaft angle at each sample (what the
    next physics step applies)."""
    sim.reset(phase_deg=10.0)
    sim.set_command(sim.ring_speed_deg_s())
    dt = sim.model.opt.timestep
    for _ in range(20):
        sim.step(97)
        start, sweep = step_interval(sim.cam_angle_deg(), sim.data.qvel[sim.idx.sun_dof], dt)
        assert sim.cam_torque() == pytest.approx(
            float(cam_torque_mean(start, sweep, sim.params.cam)), abs=1e-9
        )


def test_trajectory_files(sim, tmp_path):
    sim.reset()
    tr = sim.run(0.05, command_deg_s=sim.ring_speed_deg_s())
    assert set(COLUMNS) <= set(tr.data)
    tr.to_csv(tmp_path / "a.csv")
    tr.to_npz(tmp_path / "a.npz")
    back = Trajectory.from_npz(tmp_path / "a.npz")
    np.testing.assert_array_equal(back.phase_deg, tr.phase_deg)
    rows = (tmp_path / "a.csv").read_text().splitlines()
    assert rows[0].split(",")[:3] == ["t_s", "crank_deg", "phase_deg"]
    assert len(rows) == len(tr) + 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "a.npz"]


def test_governor_saturates_at_the_voltage_limit():
    """A 3000 deg/s command against a 2 V drive: the voltage the motor sees, read from the
    physics (MuJoCo's motor torque, R I + K w with I = torque / K; the inductance is 0),
    sits at the limit and not above it.  (``motor_voltage`` clips in Python, so it would
    read 2 V with the limit gone: then the current reached 338 kA instead of 577 A.)
    Measured: 2 V + 3.3e-5 V (the torque acts on the half-step speed, the record on the
    speed at the instant); bound 3.3e-4 V."""
    p = paper(motor__voltage_limit=2.0, cam__enabled=False)
    s = Simulator(p)
    s.reset(phase_deg=5.0)
    tr = s.run(0.05, command_deg_s=s.ring_speed_deg_s() + 3000.0, period_s=1e-3)
    K, R = p.motor.torque_constant, p.motor.resistance
    v = R * tr.motor_current_a + K * tr.carrier_speed_rad_s
    assert np.all(v <= 2.0 + 3.3e-4), v.max()
    assert np.all(v[1:] >= 2.0 - 3.3e-4), v[1:].min()  # at the limit throughout
    assert tr.motor_current_a.max() < 600.0


def test_anti_windup_holds_the_integral_at_the_limit():
    """Conditional integration (anti_windup, evvt_mj/mjmodel/csrc/governor.c): while the
    drive is at its limit and the speed error pushes further, the governor's integral does
    not grow; the same run without it winds the integral up by 0.048 rad in 30 ms."""
    grown = {}
    for aw in (True, False):
        p = paper(motor__voltage_limit=1.75, cam__enabled=False, governor__anti_windup=aw)
        s = Simulator(p)
        s.reset(phase_deg=5.0)
        i0 = float(s.data.userdata[native.UD_INT])
        tr = s.run(0.03, command_deg_s=s.ring_speed_deg_s() + 100.0, period_s=1e-3)
        K, R = p.motor.torque_constant, p.motor.resistance
        v = R * tr.motor_current_a + K * tr.carrier_speed_rad_s
        assert np.all(v[1:] >= 1.75 - 1e-3)  # saturated the whole run
        grown[aw] = float(s.data.userdata[native.UD_INT]) - i0
    assert grown[True] == 0.0
    assert grown[False] > 0.04


def test_reset_holds_the_phase_against_the_cam_load():
    """The reset preloads the governor's integral for the mean cam torque reflected to the
    carrier (k x friction, eq. (13)): held at 20 crank deg, 1500 rpm, the phase's mean over
    0.5 s stays at 20 (measured -0.22 deg: the ripple's own rectified mean) while the
    ripple swings it by 0.46 deg.  Bounds 10x measured is too wide for a ripple (it would
    pass a phase sliding to a stop); they are 2x: mean 0.45 deg, swing 1 deg."""
    s = Simulator(paper())
    s.reset(phase_deg=20.0, rpm=1500.0)
    tr = s.run(0.5, command_deg_s=s.ring_speed_deg_s())
    assert abs(tr.phase_deg.mean() - 20.0) < 0.45
    assert np.max(np.abs(tr.phase_deg - 20.0)) < 1.0


def test_speeds_are_those_of_the_instant():
    """The speed accessors give the speed at the step's instant: in the leapfrog scheme the
    mean of the half-step speeds either side, (v_k + v_(k+1)) / 2, exactly (measured
    2.9e-8 rad/s on 160 rad/s while the carrier accelerates; bound 3e-7; a speed taken a
    whole step on is off by dt/2 x acceleration, 4e-5 here)."""
    s = Simulator(paper())
    s.reset(phase_deg=10.0)
    s.set_command(s.ring_speed_deg_s() + 20.0)
    ix = s.idx
    worst = 0.0
    with s.installed():
        s.step(37)
        for _ in range(20):
            now = np.array([s.carrier_speed(), s.sun_speed(), s.ring_speed()])
            v0 = s.data.qvel.copy()
            s.step(1)
            v1 = s.data.qvel
            dofs = [ix.carrier_dof, ix.sun_dof, ix.ring_dof]
            worst = max(worst, float(np.max(np.abs(now - 0.5 * (v0[dofs] + v1[dofs])))))
            s.step(13)
    assert worst < 3e-7


def test_dampers_act_on_the_speed_at_the_instant():
    """The passive force MuJoCo applies (cam load off) is -D v(t_k), the damping matrix on
    the speed at the step's instant, during a transient on the bench preset at -20 C
    (dampers 360x the paper preset's): measured 6.5e-7 N m of 3.6 N m (second order in dt);
    bound 6.5e-6.  Dampers on the half-step speed (first order) are off by D dt/2 a,
    6.8e-5 here."""
    from evvt_mj.params.presets import bench

    s = Simulator(bench(oil__temperature_c=-20.0, cam__enabled=False))
    s.reset(phase_deg=20.0, rpm=1500.0)
    s.set_command(s.ring_speed_deg_s() + 30.0)
    worst = 0.0
    with s.installed():
        for _ in range(40):
            s.step(7)
            d = s.data
            f = -s.damping_matrix @ (d.qvel + 0.5 * s.model.opt.timestep * d.qacc)
            worst = max(worst, float(np.max(np.abs(d.qfrc_passive - f))))
    assert worst < 6.5e-6


def test_governor_without_integral_action_runs():
    """ki = 0 (a PD governor) has no periodic orbit for the integral (a pure integrator
    that does not act back): the reset holds it instead of failing with numpy's
    "Singular matrix".  Without integral action nothing supplies the hold voltage, so
    the carrier lags the ring by V / kp and the phase runs to the retard stop, which the
    run's health records."""
    from evvt_mj.params.presets import paper

    sim = Simulator(paper(governor__ki=0.0))
    sim.reset(phase_deg=20.0, rpm=1500.0)
    tr = sim.run(0.2, command_deg_s=sim.ring_speed_deg_s())
    assert np.all(np.isfinite(tr.phase_deg))
    assert tr.phase_deg[-1] < 1.0
    assert tr.meta["health"]["at_retard_stop_share"] > 0.2


# -- the thread rule ------------------------------------------------------------------
def test_a_second_thread_is_refused_while_one_drives_the_simulator():
    """One Simulator, one thread at a time: while a thread is inside installed() (as in
    run), another thread's step, reset, run, forward or set_engine_speed raises a
    RuntimeError naming the rule (stepping one mjData from two threads corrupted it or
    crashed the process); afterwards the other thread may drive it.  No sleeps: the
    holder waits on an event."""
    import threading

    from evvt_mj.sim.threads import ConcurrentUseError

    sim = Simulator(paper(cam__enabled=False))
    inside, done = threading.Event(), threading.Event()

    def hold():
        with sim.installed():
            inside.set()
            done.wait()

    t = threading.Thread(target=hold, name="holder")
    t.start()
    try:
        assert inside.wait(60)
        calls = [
            lambda: sim.step(10),
            sim.reset,
            lambda: sim.run(0.01),
            sim.forward,
            lambda: sim.set_engine_speed(2000.0),
            lambda: sim.advance(0.001),
        ]
        for call in calls:
            with pytest.raises(
                ConcurrentUseError,
                match=r"^Simulator is in use by thread "
                r"'holder': one Simulator is driven by one thread at a time",
            ):
                call()
        assert isinstance(ConcurrentUseError("x"), RuntimeError)
    finally:
        done.set()
        t.join()
    t0 = sim.time
    sim.step(10)  # free again, from this thread
    assert sim.time == pytest.approx(t0 + 10 * sim.model.opt.timestep)


def test_a_simulator_per_thread_runs_in_parallel_as_it_runs_alone():
    """The way out the error names: each thread its own Simulator; the runs are the same,
    bit for bit, as one after the other."""
    import threading

    p = paper()
    alone = Simulator(p).run(0.2, command_deg_s=lambda t, s: s.ring_speed_deg_s() + 5.0)
    out = [None, None]

    def go(i):
        s = Simulator(p)
        out[i] = s.run(0.2, command_deg_s=lambda t, s: s.ring_speed_deg_s() + 5.0)

    ts = [threading.Thread(target=go, args=(i,)) for i in range(2)]
    [t.start() for t in ts]
    [t.join() for t in ts]
    for tr in out:
        assert np.array_equal(tr.phase_deg, alone.phase_deg)
        assert np.array_equal(tr.motor_voltage_v, alone.motor_voltage_v)


#: Every public name a Simulator had when its readings and guards were mixins; none may go.
PUBLIC_API = {
    "advance",
    "cam_angle_deg",
    "cam_torque",
    "cam_torque_profile",
    "carrier_speed",
    "check",
    "crank_angle_deg",
    "damping_matrix",
    "data",
    "drive_speed",
    "drive_speed_deg_s",
    "engine_rpm",
    "forward",
    "health",
    "idx",
    "installed",
    "model",
    "motor_current",
    "motor_voltage",
    "params",
    "phase_deg",
    "phaser_deg",
    "play_deg",
    "reference_deg",
    "register_arguments",
    "reset",
    "ring_speed",
    "ring_speed_deg_s",
    "run",
    "sensor_events",
    "set_cam_torque_extra",
    "set_command",
    "set_engine_speed",
    "set_voltage",
    "speed_now",
    "state",
    "step",
    "steps_in",
    "sun_speed",
    "time",
    "tooth_forces",
}


def test_no_public_name_of_the_simulator_is_gone(sim):
    names = {n for n in set(dir(Simulator)) | set(vars(sim)) if not n.startswith("_")}
    assert PUBLIC_API - names == set()


def test_readings_and_guards_take_explicit_inputs_not_the_simulator():
    """Composed, not mixed in: they import no simulator, take none, and read private
    attributes only of themselves (``self._x``, never ``other._x``)."""
    import ast
    import inspect
    from pathlib import Path

    from evvt_mj.sim import guards, readings

    assert Simulator.__bases__ == (object,)
    for mod, cls in ((readings, readings.Readings), (guards, guards.Guards)):
        path = Path(mod.__file__)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                assert "simulator" not in (node.module or ""), (path.name, node.lineno)
            if (
                isinstance(node, ast.Attribute)
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
            ):
                assert isinstance(node.value, ast.Name) and node.value.id == "self", (
                    path.name,
                    node.lineno,
                    ast.unparse(node),
                )
        for p in inspect.signature(cls).parameters.values():
            assert "sim" not in p.name and "Simulator" not in str(p.annotation), (cls, p)


def test_the_simulator_answers_with_its_readings_and_guards():
    """Every named accessor of the Readings is the simulator's too, with the same value,
    also after an engine-speed change (the drive command they share); the health account
    is the guards', a new one at each reset."""
    from evvt_mj.sim.readings import Readings

    s = Simulator(paper(gears__mesh_efficiency=0.98, belt__stiffness=2e3))  # all readings differ
    s.reset(phase_deg=20.0)
    s.set_engine_speed(1800.0)
    s.run(0.02, command_deg_s=s.ring_speed_deg_s() + 30.0)
    accessors = [n for n, f in vars(Readings).items() if not n.startswith("_")]
    assert len(accessors) >= 19 and set(accessors) <= set(dir(Simulator))
    for name in accessors:
        if name == "time":
            assert s.time == s.readings.time == s.data.time
        elif name == "speed_now":
            for dof in range(s.model.nv):
                assert s.speed_now(dof) == s.readings.speed_now(dof)
        else:
            a, b = getattr(s, name)(), getattr(s.readings, name)()
            assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b, name
    assert s.engine_rpm() == 1800.0
    assert s.tooth_forces().shape == (3, 2) and np.any(s.tooth_forces() != 0.0)
    h = s.health
    assert h is s.guards.health and h.summary()["time_s"] == pytest.approx(0.02)
    s.reset()
    assert s.health is s.guards.health and s.health is not h
    assert s.health.summary()["time_s"] == 0.0


def test_the_voltage_limit_follows_the_engine_speed_everywhere():
    """With a speed-dependent supply (the bench preset's ``motor.voltage_limit_slope``) an
    engine-speed change while installed moves the limit into the callback's anti-windup
    bound, the dcmotor, the health account and the readings' clamp alike."""
    from evvt_mj.params.presets import bench
    from evvt_mj.sim.simulator import rpm_to_ring_speed

    s = Simulator(bench())
    mo = s.params.motor
    assert mo.voltage_limit_slope > 0
    s.reset(phase_deg=10.0, rpm=2000.0)
    with s.installed():
        s.set_command(s.ring_speed_deg_s() + 5e5)  # far beyond the limit
        s.step(20)
        v = mo.drive_voltage_limit(rpm_to_ring_speed(2000.0))
        assert s.motor_voltage() == v
        s.set_engine_speed(4000.0)
        s.step(20)
    v4 = mo.drive_voltage_limit(rpm_to_ring_speed(4000.0))
    assert v4 > v
    assert s.motor_voltage() == v4 == s.health.voltage_limit
    assert s.register_arguments()["gov"][4] == v4
    assert s.model.actuator_gainprm[s.idx.motor_id, 7] == v4


# -- the readout: every reading in one call of the C core ----------------------------------
READOUT_PRESETS = {
    "paper": {},
    "belt, lossy meshes": {"gears__mesh_efficiency": 0.98, "belt__stiffness": 2e3},
    "meshes with play": {"gears__backlash": 2e-5},
    "elastic meshes": {
        "gears__mesh_stiffness": 5e5,
        "gears__mesh_damping": 5.0,
        "solver__timestep": 5e-5,
    },
    "governor off": {"governor__enabled": False},
    "cam load off": {"cam__enabled": False},
}


@pytest.mark.parametrize("over", READOUT_PRESETS.values(), ids=READOUT_PRESETS)
def test_the_readout_is_each_reading_of_the_state(over):
    """Each reading is its formula of the raw mjData, bit for bit (the core's readout,
    evvt_mj/mjmodel/csrc/readout.c, is where the accessors' formulas live): angles
    2 x degrees of their sensors, speeds v + (dt/2) a, the motor's voltage and current,
    the cam torque; with the ring drive's command, MuJoCo's warnings and the mesh
    violation the guards read, and the same Instant from instant() and the guards."""
    p = paper(**over)
    s = Simulator(p)
    s.reset(phase_deg=20.0, rpm=1800.0)
    if p.governor.enabled:
        checked = s.run(0.03, command_deg_s=s.ring_speed_deg_s() + 3000.0)  # to the limit
    else:
        checked = s.run(0.03, voltage_v=40.0)
    m, d, ix, r = s.model, s.data, s.idx, s.readings

    def sensor(name):
        return float(d.sensordata[m.sensor_adr[m.sensor(name).id]])

    def deg2(x):
        return math.degrees(x) * 2.0

    rigid = p.belt.rigid
    speeds = [float(d.qvel[i]) + (0.5 * m.opt.timestep) * float(d.qacc[i]) for i in range(m.nv)]
    K, R, vmax = p.motor.torque_constant, p.motor.resistance, s.guards.health.voltage_limit
    c = float(d.ctrl[ix.motor_ctrl])
    if p.governor.enabled:
        w = speeds[ix.carrier_dof]
        kdm = motor_controller_gain(p)
        tau = kdm * (c - w) + float(d.ctrl[ix.motor_ctrl + 1])
        volts = min(max(R / K * tau + K * w, -vmax), vmax)
    else:
        volts = min(max(c, -vmax), vmax)
    assert abs(volts) == vmax  # at the limit: the clamp is read
    want = (
        float(d.time),
        deg2(sensor("ring_angle" if rigid else "crank_angle")),
        deg2(sensor("phase" if rigid else "timing")),
        deg2(sensor("phase")),
        speeds[ix.drive_dof],
        speeds[ix.ring_dof],
        speeds[ix.carrier_dof],
        speeds[ix.sun_dof],
        volts,
        sensor("motor_torque") / K,
        float(d.userdata[native.UD_CAM]) if p.cam.enabled else 0.0,
    )
    now = s.instant()
    assert np.array(now).tobytes() == np.array(want).tobytes()
    assert now == r.instant() == s.step(0)
    assert (
        [s.speed_now(i) for i in range(m.nv)]
        == speeds
        == [s.speed_now(i - m.nv) for i in range(m.nv)]
    )
    with pytest.raises(IndexError, match=f"dof = {m.nv}: must be in -{m.nv} .. {m.nv - 1}"):
        s.speed_now(m.nv)
    out = r.readout(vmax)
    assert out[native.RO_RINGCMD] == float(d.ctrl[ix.ring_ctrl])
    assert out[native.RO_WARNINGS] == 0
    # the mesh violation: a mesh tendon's largest distance from its rest length beyond the
    # play, NaN lengths left out (the guards' for rigid meshes and meshes with play)
    free, big = 0.5 * p.gears.backlash, 0.0
    for pair in ix.mesh_tendon:
        for t in pair:
            big = max(big, abs(float(d.ten_length[t]) - float(m.tendon_length0[t])) - free)
    assert out[native.RO_MESH] == big
    if p.gears.mesh_kind != "elastic":
        assert checked.meta["health"]["max_mesh_violation_m"] > 0.0
    d.warning[mujoco.mjtWarning.mjWARN_BADCTRL].number = 2
    assert r.readout(vmax)[native.RO_WARNINGS] == 1
    d.warning[mujoco.mjtWarning.mjWARN_BADCTRL].number = 0


def motor_controller_gain(p) -> float:
    """The dcmotor's own velocity gain [N m s/rad] (evvt_mj.physics.governor)."""
    from evvt_mj.physics.governor import motor_controller

    return motor_controller(p).controller[2]


def test_steps_in_a_block_are_the_steps_outside_it():
    """step() inside installed() (a closed loop's periods, the steps at once) and outside
    it (the callbacks installed for the call) give the same state and readings, bit for
    bit, and the same guards (time, health)."""
    p = paper()
    a, b = Simulator(p), Simulator(p)
    for s in (a, b):
        s.reset(phase_deg=30.0)
        s.set_command(s.ring_speed_deg_s() - 200.0)
    with a.installed():
        got = [a.step(n) for n in (1, 7, 50, 13)]
    want = [b.step(n) for n in (1, 7, 50, 13)]
    assert got == want
    for x, y in ((a.data.qpos, b.data.qpos), (a.data.qvel, b.data.qvel)):
        assert x.tobytes() == y.tobytes()
    assert a.data.userdata.tobytes() == b.data.userdata.tobytes()
    assert a.health.summary() == b.health.summary()


def test_a_reset_to_a_held_state_seen_before_puts_the_same_state():
    """The governor's orbit is computed once per (phase, rpm) and kept: a reset there again,
    after others, is bit for bit the first one, as a new simulator's."""
    p = paper()
    s = Simulator(p)

    def state(sim):
        d = sim.data
        return np.concatenate([d.qpos, d.qvel, d.userdata, d.qacc, d.sensordata]).tobytes()

    s.reset(phase_deg=12.0, rpm=2500.0)
    first = state(s)
    s.reset(phase_deg=30.0, rpm=1000.0)
    s.reset(phase_deg=12.0, rpm=2500.0)
    assert state(s) == first
    fresh = Simulator(p)
    fresh.reset(phase_deg=12.0, rpm=2500.0)
    assert state(fresh) == first


def test_the_readout_refuses_addresses_outside_its_data():
    """The C readout reads where it is told: an address outside the mjData's arrays is
    refused when it is bound, naming the entry, its value and the range."""
    s = Simulator(paper())
    ro = s.readings.readout
    ints, dbls = ro._ints.tolist(), ro._dbl.tolist()
    for k, v, rule in (
        (native.RI_SUN, s.model.nv, "a dof"),
        (native.RI_TORQUE, -1, "a sensor"),
        (native.RI_N, s.model.ntendon, "a tendon"),
    ):
        bad = list(ints)
        bad[k] = v
        with pytest.raises(ValueError, match=rf"\({rule}\) = {v}: must be in 0 \.\. "):
            native.Readout(s.data, bad, dbls)
    with pytest.raises(ValueError, match=rf"must be {native.RI_N} and {native.RD_N} numbers"):
        native.Readout(s.data, ints + [0], dbls)  # one tendon id too many
