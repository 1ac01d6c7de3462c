# evvt_mj.validate: physics-vs-analytic checks of the MuJoCo model, each naming its equation.
"""The checks behind ``evvt validate`` and the test suite (both call these functions).

Each check returns :class:`Row` objects: quantity, analytic value, MuJoCo value, error,
tolerance and verdict.  Errors are as stated in each check's docstring (absolute, or
relative to a named scale); a row passes when error <= tolerance.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import control as ct
import mujoco
import numpy as np

from . import analytic, kinematics
from .params import EVVTParams
from .presets import paper
from .simulator import Simulator

__all__ = ["Row", "ALL_CHECKS", "check_paper_transfer_functions", "check_willis",
           "check_phase_integral", "check_open_loop_steps", "check_governor_loop",
           "check_reflected_inertia", "check_reflected_damping", "check_tooth_forces",
           "check_timestep_convergence", "check_mesh_violation", "reflected_inertia_from_model",
           "reflected_damping_from_model", "JGEARS_TOL", "ENVELOPE_GEARS",
           "ENVELOPE_RPMS", "envelope_points", "envelope_checks"]


@dataclass
class Row:
    """One check result."""

    check: str
    quantity: str
    analytic: float
    mujoco: float
    error: float
    tolerance: float
    unit: str = ""
    point: str = ""          # the operating point (preset, gears, rpm) of an envelope row

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)

    @property
    def verdict(self) -> str:
        return "pass" if self.passed else "FAIL"

    def as_dict(self) -> dict:
        d = asdict(self)
        d["verdict"] = self.verdict
        return d


#: Tolerance of the 4-significant-digit comparisons: after rounding, two numbers are either
#: equal (error 0, or float round-off below 1e-12) or differ by at least 1e-4 relative.
SIG_TOL = 1e-12


def _phasing(p: EVVTParams, deg_s: float) -> float:
    """A carrier speed offset [deg/s] that phases as fast as ``deg_s`` does on Table 1's
    gears (k = 3): the same phase rate, 2 k x offset crank deg/s (eq. (5)), for any gear
    set, so every check's run stays clear of the end stops."""
    return deg_s * 3.0 / p.gears.k


def _sig(x: float, n: int = 4) -> float:
    return float(f"{x:.{n - 1}e}")


# -- eqs. (33), (34), (40): the preset reproduces the paper's printed numbers -------------
def check_paper_transfer_functions(p: EVVTParams | None = None) -> list[Row]:
    """Ge (33), Gm (34) and the state-space plant (40) from the paper preset, against the
    printed coefficients, to 4 significant digits.  The error is the largest relative
    difference after rounding both to 4 significant digits (0 = equal)."""
    p = paper() if p is None else p
    rows = []

    def tf_row(name, sys, num, den):
        n = np.atleast_1d(np.squeeze(sys.num[0][0]))
        d = np.atleast_1d(np.squeeze(sys.den[0][0]))
        # write as gain/(tau s + 1): normalise by the constant denominator term
        n, d = n / d[-1], d / d[-1]
        ours = list(n) + list(d)
        theirs = list(num) + list(den)
        err = max(abs(_sig(a) - _sig(b)) / max(abs(_sig(b)), 1e-300) for a, b in zip(ours, theirs))
        rows.append(Row(name, "coefficients, 4 sig. digits", theirs[0], ours[0], err, SIG_TOL))

    tf_row("eq. (33) Ge", analytic.Ge(p), [45.0], [0.2, 1.0])
    tf_row("eq. (34) Gm", analytic.Gm(p), [-5.0], [0.2, 1.0])
    ss = analytic.plant_ss(p)
    a_pap = [-1455, -23023, -2250, 0]
    c_pap = [0, 8100, 135130, 13500]
    errs = [abs(_sig(x) - _sig(y)) / abs(_sig(y)) for x, y in zip(ss.A[0], a_pap) if y]
    errs += [abs(_sig(x) - _sig(y)) / abs(_sig(y)) for x, y in zip(ss.C[0], c_pap) if y]
    errs += [abs(ss.C[0][0]) / 8100.0, abs(ss.A[0][3])]
    shape_ok = (np.allclose(ss.A[1:], np.eye(4)[:3]) and np.allclose(ss.B.ravel(), [1, 0, 0, 0])
                and np.allclose(ss.D, 0))
    rows.append(Row("eq. (40) plant", "A row 1, C, 4 sig. digits", a_pap[1], float(ss.A[0][1]),
                    max(errs) if shape_ok else math.inf, SIG_TOL))
    return rows


# -- eqs. (1) and (9): Willis and planet speeds from body angular velocities ---------------
def _body_wz(sim, name):
    m, d = sim.model, sim.data
    return float(d.cvel[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)][2])


def check_willis(rpms=(600.0, 3000.0, 6000.0), cam=(False, True), duration=0.2,
                 tol=1e-4, base: EVVTParams | None = None) -> list[Row]:
    """Eq. (1) Willis and eq. (9) planet relations evaluated on the bodies' angular
    velocities (mjData.cvel, world z) while phasing (command = ring speed + 20 deg/s).
    Error: largest |residual| over the run divided by the ring speed.  ``base``: the
    parameters (default the paper preset).

    Measured (dt 5e-5 s): cam off 6.9e-8 (600 rpm) and less; cam on 4.0e-5 / 4.4e-5
    (Willis / planet) at 600 rpm, 1.5e-5 at 3000, 8.8e-6 at 6000; over the envelope the
    bench preset at 600 rpm, 5.4e-5 / 6.0e-5.  The bar 1e-4 (issue 2's) sits 1.7x above
    that worst point, not 10x: the residual is the gear meshes' soft-constraint slip
    under the cam load's preload steps (solref 2 dt, MuJoCo's floor), proportional to dt
    and largest at low rpm; it is what keeps dt at 5e-5 s (README, Validation)."""
    rows = []
    base = paper() if base is None else base
    for c in cam:
        p = base.replace(cam__enabled=c)
        sim = Simulator(p)
        g = p.gears
        for rpm in rpms:
            sim.reset(phase_deg=10.0, rpm=rpm)
            sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
            w1 = w9 = 0.0
            n = sim.steps_in(duration)
            with sim.installed():
                for _ in range(n // 10):
                    sim.step(10)
                    wr, wc, ws = (_body_wz(sim, b) for b in ("ring", "carrier", "sun"))
                    w1 = max(w1, abs(kinematics.willis_residual(wr, wc, ws, g.sun_teeth,
                                                                g.ring_teeth)) / wr)
                    for i in range(g.n_planets):
                        wp = _body_wz(sim, f"planet_{i}")
                        res = wp - kinematics.planet_speed(wc, ws, g.sun_teeth, g.planet_teeth)
                        w9 = max(w9, abs(res) / wr)
            tag = f"{rpm:.0f} rpm, cam {'on' if c else 'off'}"
            rows.append(Row("eq. (1) Willis", f"residual / ring speed, {tag}", 0.0, w1, w1, tol))
            rows.append(Row("eq. (9) planet", f"residual / ring speed, {tag}", 0.0, w9, w9, tol))
    return rows


# -- eqs. (3), (5): phase from the bodies vs phase integrated from shaft speeds ------------
def check_phase_integral(duration=10.0, rpm=1500.0, tol=1e-3,
                         base: EVVTParams | None = None) -> list[Row]:
    """Cam phase of the model (sun - ring, eq. (3)) against eq. (5) integrated from the
    carrier and ring speeds, with the cam load on, command = ring speed + 2 sin(pi t)
    deg/s.  The speeds are summed as MuJoCo integrates positions (semi-implicit Euler:
    q += dt v_new), so the difference is the gear meshes' compliance.  Error: |difference|
    after ``duration`` [crank deg].  Measured: 6.8e-5 crank deg (paper, 1500 rpm, 10 s);
    over the envelope (2 s) at most 7.4e-5 (bench, 600 rpm); bar 1e-3."""
    p = paper() if base is None else base
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=rpm)
    dt = sim.model.opt.timestep
    n = sim.steps_in(duration)
    d, ix = sim.data, sim.idx
    wr0 = sim.ring_speed_deg_s()
    rate = 0.0
    gain = float(kinematics.phase_rate_deg(0.0, 1.0, p.gears.sun_teeth, p.gears.ring_teeth))
    phase0 = sim.phase_deg()
    with sim.installed():
        k = 50
        for i in range(n // k):
            sim.set_command(wr0 + 2.0 * math.sin(math.pi * d.time))
            for _ in range(k):
                mujoco.mj_step(sim.model, d)
                rate += d.qvel[ix.carrier_dof] - d.qvel[ix.ring_dof]
        mujoco.mj_forward(sim.model, d)
    integ = phase0 + gain * dt * rate
    model = sim.phase_deg()
    return [Row("eq. (5) phase integral", f"phase after {duration:g} s, cam load on [crank deg]",
                integ, model, abs(model - integ), tol, "deg")]


def _step_dev(t, y, sys, amp):
    resp = ct.forced_response(sys, T=t, U=np.full_like(t, amp))
    ya = np.asarray(resp.outputs).ravel()
    return float(np.max(np.abs(y - ya))), float(ya[-1])


# -- eqs. (19), (20): open-loop steps with the governor off ---------------------------------
def check_open_loop_steps(duration=1.0, rpm=1500.0, tol=3e-3,
                          base: EVVTParams | None = None) -> list[Row]:
    """Governor off, cam profile off: a voltage step against Ge (19) and a load-torque step
    against Gm (20).  Error: max |carrier speed deviation - analytic| over the run,
    divided by the analytic final value.  Measured: 1.25e-4 for both (paper, 1500 rpm);
    over the envelope at most 2.9e-4 (bench, 6000 rpm); bar 3e-3 (was 1 %, about 80x the
    model's error: a dropped oil film passed it).  The bar cannot see an error in B below
    about 0.3 %: :func:`check_reflected_damping` checks the dampers themselves."""
    p = (paper() if base is None else base).replace(governor__enabled=False, cam__enabled=False)
    rows = []
    for name, amp, start in (("eq. (19) Ge", 1e-3, 5.0), ("eq. (20) Gm", 1e-2, 40.0)):
        sim = Simulator(p)
        sim.reset(phase_deg=start, rpm=rpm)
        w0 = sim.carrier_speed()
        v0 = sim.data.ctrl[sim.idx.motor_ctrl]
        if name.endswith("Ge"):
            tr = sim.run(duration, voltage_v=v0 + amp, period_s=1e-3)
            sys = analytic.Ge(p)
        else:
            sim.set_cam_torque_extra(amp)
            tr = sim.run(duration, voltage_v=v0, period_s=1e-3)
            sys = analytic.Gm(p)
        y = tr.carrier_speed_rad_s - w0
        dev, final = _step_dev(tr.t_s, y, sys, amp)
        rows.append(Row(name, f"step response, max dev / final ({amp:g} {'V' if 'Ge' in name else 'N m'})",
                        final, float(y[-1]), dev / abs(final), tol, "rad/s"))
    return rows


# -- governor loop T(s) and plant (40) --------------------------------------------------------
def check_governor_loop(duration=1.0, rpm=1500.0, amp_deg_s=2.0, tol_speed=4e-3,
                        tol_phase=1e-4, base: EVVTParams | None = None) -> list[Row]:
    """Governor (35) closed, cam off: a speed-command step of ``amp_deg_s`` against T(s)
    (error: max |deviation| / final) and the phase against (40) (error: max |deviation|
    over the run [crank deg]).  Measured: T(s) 3.4e-4 (paper, 1500 rpm; the envelope's
    largest too), (40) 6.1e-6 crank deg (envelope: 8.1e-6, paper 24/72/24 at 6000 rpm);
    bars 4e-3 and 1e-4 crank deg (were 0.01 and 0.05)."""
    p = (paper() if base is None else base).replace(cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    w0 = sim.carrier_speed()
    ph0 = sim.phase_deg()
    tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + amp_deg_s, period_s=1e-3)
    y = np.degrees(tr.carrier_speed_rad_s - w0)
    dev, final = _step_dev(tr.t_s, y, analytic.governor_loop(p), amp_deg_s)
    dph, fph = _step_dev(tr.t_s, tr.phase_deg - ph0, analytic.plant_ss(p), amp_deg_s)
    return [Row("T(s) governor loop", f"speed step, max dev / final ({amp_deg_s:g} deg/s)",
                final, float(y[-1]), dev / abs(final), tol_speed, "deg/s"),
            Row("eq. (40) plant", f"phase over {duration:g} s, max dev [crank deg]",
                fph, float(tr.phase_deg[-1] - ph0), dph, tol_phase, "deg")]


# -- eq. (14): reflected inertia ----------------------------------------------------------------
def reflected_inertia_from_model(sim: Simulator) -> float:
    """Jgears [kg m^2] from the compiled model's mass matrix: 2 x kinetic energy of a
    constraint-consistent motion with the ring held and the carrier at 1 rad/s, minus
    the carrier's own inertia (armature + plate).  The motion is the null space of the
    mesh constraint Jacobian with the ring fixed, so it is the model's own kinematics."""
    m, d, ix = sim.model, sim.data, sim.idx
    v = _carrier_motion(sim)
    Mv = np.zeros(m.nv)
    mujoco.mj_mulM(m, d, Mv, v)
    carrier_own = m.dof_armature[ix.carrier_dof] + sim.params.gears.carrier_mass_props[1]
    return float(v @ Mv - carrier_own)


#: Bar of the eq. (14) rows [relative]: both sides are exact (the mass matrix of the
#: constrained motion against the formula), measured 1.2e-14 .. 1.1e-13, float round-off.
JGEARS_TOL = 1e-9

_GEAR_CASES = (("paper 30/60/15, 3 planets", {}),
               ("24/72/24, 3 planets", dict(gears__sun_teeth=24, gears__ring_teeth=72,
                                            gears__planet_teeth=24, gears__n_planets=3)),
               ("paper 30/60/15, 1 planet", dict(gears__n_planets=1)))


def check_reflected_inertia(tol=JGEARS_TOL) -> list[Row]:
    """Jgears of eq. (14) from the model's mass matrix vs the analytic formula, for the
    paper gears and for sun 24 / ring 72 / planet 24 with 3 planets.  Error: relative.
    Measured 1.2e-14 .. 1.1e-13 (round-off; bar 1e-9, was 5e-3)."""
    rows = []
    for label, kw in _GEAR_CASES:
        p = paper(**kw)
        sim = Simulator(p)
        jm = reflected_inertia_from_model(sim)
        ja = analytic.reflected_inertia(p)
        rows.append(Row("eq. (14) Jgears", label, ja, jm, abs(jm - ja) / ja, tol, "kg m^2"))
    return rows


# -- eq. (16): B, the dampers seen at the carrier ------------------------------------------------
def _carrier_motion(sim: Simulator) -> np.ndarray:
    """Generalised velocity of the model's own constrained motion with the ring held and
    the carrier at 1 rad/s (the null space of the mesh constraint Jacobian)."""
    m, d = sim.model, sim.data
    mujoco.mj_forward(m, d)
    ix = sim.idx
    rows = [i for i in range(d.nefc) if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY]
    J = d.efc_J.reshape(d.nefc, m.nv)[rows] if d.nefc else np.zeros((0, m.nv))
    free = [i for i in range(m.nv) if i not in (ix.ring_dof, ix.carrier_dof)]
    v_free, *_ = np.linalg.lstsq(J[:, free], -J[:, ix.carrier_dof], rcond=None)
    v = np.zeros(m.nv)
    v[ix.carrier_dof] = 1.0
    v[free] = v_free
    return v


def reflected_damping_from_model(sim: Simulator) -> float:
    """B of eq. (16) [N m s/rad] from the dampers the simulator applies: v^T D v with D
    its damping matrix (``Simulator.damping_matrix``, the compiled model's joint and
    tendon damping) and v the model's constrained motion with the ring held and the
    carrier at 1 rad/s (the dissipated power at unit carrier speed)."""
    v = _carrier_motion(sim)
    return float(v @ sim.damping_matrix @ v)


def check_reflected_damping(tol=1e-9) -> list[Row]:
    """B of eq. (16), motor bearings plus the oil films reflected to the carrier: the
    simulator's damping matrix on the model's own constrained motion against
    :func:`evvt_mj.analytic.mechanical_damping`, for the gear sets of
    :func:`check_reflected_inertia` (paper preset) and the bench preset at -20 C.  The
    coefficients of each film are shared (:func:`evvt_mj.oil.gear_set_damping`; a hand
    Petroff calculation in tests/test_oil.py checks them), the ratios they are reflected
    by are not.  Error: relative.  Measured at most 4e-16 (round-off); bar 1e-9.  A
    dropped film (the carrier bearing, 3.5e-4 of the carrier's B + K^2/R) moved the
    open-loop steps by less than their bar."""
    from .presets import bench
    rows = []
    cases = [(label, paper(**kw)) for label, kw in _GEAR_CASES]
    cases.append(("bench, 5W-20 at -20 C", bench(oil__temperature_c=-20.0)))
    for label, p in cases:
        sim = Simulator(p)
        bm = reflected_damping_from_model(sim)
        ba = analytic.mechanical_damping(p)
        rows.append(Row("eq. (16) B", label, ba, bm, abs(bm - ba) / ba, tol, "N m s/rad"))
    return rows


# -- eqs. (8), (10), (13)-(14): tooth forces ----------------------------------------------------------------
def check_tooth_forces(duration=0.3, tol=0.01, rpm: float | None = None,
                       base: EVVTParams | None = None, tol_exact=1e-13) -> list[Row]:
    """Tooth (constraint) forces against the free-body equations, oil off (the paper
    ignores friction), cam load on, while phasing: (8) on the sun, (10) on each planet and
    the reduced carrier load (13)-(14).  Error: largest |residual| over the samples
    divided by the largest |reference| of that equation.  (8) and (10) hold to round-off
    (measured 5.9e-16 and 1.0e-15; envelope at most 6.5e-15): bar ``tol_exact`` 1e-13
    (was 0.01).  (13)-(14) leaves out the ring's tiny acceleration and the planets'
    own spin inertia terms the formula folds into Jgears: measured 2.7e-4 (paper, 1500
    rpm), envelope at most 8.7e-4 (paper 24/72/24, 6000 rpm); bar ``tol`` 0.01."""
    p = (paper() if base is None else base).replace(oil__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
    g = p.gears
    rs, rp, rr = g.sun_radius, g.planet_radius, g.ring_radius
    js = g.sun_mass_props[1]
    jp = g.planet_mass_props[1]
    jgears = analytic.reflected_inertia(p)
    d, ix = sim.data, sim.idx
    res = {"8": [0.0, 0.0], "10": [0.0, 0.0], "14": [0.0, 0.0]}
    with sim.installed():
        for _ in range(sim.steps_in(duration) // 20):
            sim.step(20)
            f = sim.tooth_forces()                        # tangential [N], (sp, pr)
            tcam = sim.cam_torque()
            acc = d.qacc
            # (8): sum F_t rs - Tcam = Js dws/dt
            lhs, ref = rs * f[:, 0].sum() - tcam, js * acc[ix.sun_dof]
            res["8"] = [max(res["8"][0], abs(lhs - ref)), max(res["8"][1], abs(tcam))]
            # (10): (F_sp + F_pr) rp = Jp dwp/dt (absolute planet acceleration)
            for i, dof in enumerate(ix.planet_dof):
                lhs = rp * (f[i, 0] + f[i, 1])
                ref = jp * (acc[ix.carrier_dof] + acc[dof])
                res["10"] = [max(res["10"][0], abs(lhs - ref)),
                             max(res["10"][1], abs(rp * f[i, 0]))]
            # (13)-(14): carrier load from the teeth = Jgears dwc/dt + k Tcam
            tload = -(-rs * f[:, 0].sum() + rr * f[:, 1].sum())
            ref = jgears * acc[ix.carrier_dof] + g.k * tcam
            res["14"] = [max(res["14"][0], abs(tload - ref)), max(res["14"][1], abs(ref))]
    names = {"8": "eq. (8) sun", "10": "eq. (10) planet", "14": "eqs. (13)-(14) carrier load"}
    # analytic column: max |reference| [N m]; MuJoCo column: max |residual| [N m]
    return [Row(names[k], "max |residual| / max |reference|", v[1], v[0], v[0] / v[1],
                tol if k == "14" else tol_exact, "N m") for k, v in res.items()]


# -- timestep convergence -------------------------------------------------------------------------
def check_timestep_convergence(dt=None, duration=1.0, tol=5e-3, rpm: float | None = None,
                               base: EVVTParams | None = None) -> list[Row]:
    """Phase after a 1 s phasing run (cam load on, command ring + 4 deg/s, from 10 to about
    33 crank deg, clear of the end stops) at dt and dt/2; dt defaults to the paper
    preset's SolverParams.timestep (the default step, chosen by
    scripts/timestep_envelope.py over the whole operating envelope).
    Error: |difference| [crank deg].  Measured 3.7e-4 crank deg (paper, 1500 rpm); over
    the envelope at most 5.5e-4 (paper 24/72/24, 1500 rpm); bar 5e-3 (was 0.01)."""
    p = paper() if base is None else base
    dt = p.solver.timestep if dt is None else dt
    out = []
    for h in (dt, dt / 2):
        sim = Simulator(p.replace(solver__timestep=h))
        sim.reset(phase_deg=10.0, rpm=rpm)
        tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + _phasing(p, 4.0))
        out.append(tr.phase_deg[-1])
    return [Row("timestep convergence", f"phase after {duration:g} s, dt={dt:g} vs dt/2",
                out[1], out[0], abs(out[0] - out[1]), tol, "deg")]


def check_mesh_violation(duration=0.5, tol=1e-6, rpm: float | None = None,
                         base: EVVTParams | None = None) -> list[Row]:
    """Largest gear-mesh equality violation [m of pitch arc] under the cam load while
    phasing: the measured bound behind the mesh solref/solimp choice.  Measured 5.4e-8 m
    (paper, 1500 rpm); over the envelope at most 2.7e-7 (bench, 600 rpm); bar 1e-6
    (3.8x that worst point: the violation is the mesh constraint's softness, the
    same slip as the Willis rows')."""
    p = paper() if base is None else base
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
    d = sim.data
    worst = 0.0
    with sim.installed():
        for _ in range(sim.steps_in(duration) // 5):
            sim.step(5)
            eq = d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
            worst = max(worst, float(np.max(np.abs(d.efc_pos[:d.nefc][eq]))))
    return [Row("mesh compliance", "max equality violation [m]", 0.0, worst, worst, tol, "m")]


ALL_CHECKS = (check_paper_transfer_functions, check_willis, check_phase_integral,
              check_open_loop_steps, check_governor_loop, check_reflected_inertia,
              check_reflected_damping, check_tooth_forces, check_timestep_convergence,
              check_mesh_violation)


# -- the checks across the operating envelope -------------------------------------------------
#: Gear sets of ``evvt validate --envelope``: Table 1's and one with k = 4.
ENVELOPE_GEARS = {"30/60/15 x3": {}, "24/72/24 x3": dict(gears__sun_teeth=24, gears__ring_teeth=72,
                                                           gears__planet_teeth=24,
                                                           gears__n_planets=3)}
#: Engine speeds [rpm] of ``evvt validate --envelope``.
ENVELOPE_RPMS = (600.0, 1500.0, 6000.0)


def envelope_points():
    """The operating points of ``evvt validate --envelope``: (label, parameters, rpm) for
    both presets x :data:`ENVELOPE_GEARS` x :data:`ENVELOPE_RPMS`."""
    from .presets import PRESETS
    for preset in ("paper", "bench"):
        for glabel, gkw in ENVELOPE_GEARS.items():
            p = PRESETS[preset](**gkw)
            for rpm in ENVELOPE_RPMS:
                yield f"{preset} {glabel} {rpm:g} rpm", p, rpm


def envelope_checks(progress=None) -> list[Row]:
    """The checks that hold at any operating point, at every point of
    :func:`envelope_points`, each row tagged with its point: Willis and planet (1), (9)
    with the cam load on, the phase integral (5) over 2 s, the open-loop steps (19)-(20),
    the governor loop T(s) and (40) against the preset's own analytic twin, the tooth
    forces (8), (10), (13)-(14), timestep convergence and mesh compliance; per gear set
    the reflected inertia (14).  (33)-(34) are the paper preset's fit targets and are
    checked by plain ``evvt validate``.  ``progress(label)`` is called before each point."""
    rows: list[Row] = []
    seen = set()
    for label, p, rpm in envelope_points():
        if progress:
            progress(label)
        out = (check_willis(rpms=(rpm,), cam=(True,), base=p)
               + check_phase_integral(duration=2.0, rpm=rpm, base=p)
               + check_open_loop_steps(rpm=rpm, base=p)
               + check_governor_loop(rpm=rpm, base=p)
               + check_tooth_forces(rpm=rpm, base=p)
               + check_timestep_convergence(rpm=rpm, base=p)
               + check_mesh_violation(rpm=rpm, base=p))
        gears = label.rsplit(" ", 2)[0]
        if gears not in seen:
            seen.add(gears)
            sim = Simulator(p)
            jm, ja = reflected_inertia_from_model(sim), analytic.reflected_inertia(p)
            out.append(Row("eq. (14) Jgears", "mass matrix vs formula", ja, jm,
                           abs(jm - ja) / ja, JGEARS_TOL, "kg m^2"))
        for r in out:
            r.point = label
        rows += out
    return rows
