# evvt_mj.validate: physics-vs-analytic checks of the MuJoCo model, each naming its equation.
"""The checks behind ``evvt validate`` and the test suite (both call these functions).

Each check returns :class:`Row` objects.  A row compares one quantity, in one unit: a
``reference`` (the analytic formula, the paper's printed number, the half-step run, or 0
for a residual) against the ``model`` value (the MuJoCo model's; for eqs. (33), (34) and
(40) the preset's analytic model).  Its error is of one of two kinds, named by ``kind``:

* ``"abs"``: ``|model - reference|``, in the row's unit, against a tolerance in that unit;
* ``"rel"``: ``|model - reference| / scale``, dimensionless, where ``scale`` (in the row's
  unit) is named in the quantity (the reference itself, the analytic final value, ...).

Where a check takes the worst of a run or of several numbers, the row reports the pair at
that worst point, so the identity above holds for every row.  A row passes when
error <= tolerance.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import control as ct
import mujoco
import numpy as np

from . import analytic, drivetrain, kinematics
from .params import EVVTParams
from .presets import paper
from .simulator import Simulator

__all__ = ["Row", "ALL_CHECKS", "check_paper_transfer_functions", "check_willis",
           "check_phase_integral", "check_open_loop_steps", "check_governor_loop",
           "check_reflected_inertia", "check_reflected_damping", "check_tooth_forces",
           "check_timestep_convergence", "check_mesh_violation", "check_belt_mode",
           "belt_ringdown", "reflected_inertia_from_model", "reflected_damping_from_model",
           "JGEARS_TOL", "ENVELOPE_GEARS",
           "ENVELOPE_RPMS", "envelope_points", "envelope_checks"]

#: The error kinds of a :class:`Row`.
KINDS = ("abs", "rel")


@dataclass
class Row:
    """One check result: ``reference`` vs ``model`` [``unit``] and its error.

    ``kind`` ``"abs"``: error = ``|model - reference|`` [``unit``]; ``"rel"``: error =
    ``|model - reference| / scale`` (``scale`` in ``unit``; dimensionless error).  The
    tolerance is in the error's unit.
    """

    check: str
    quantity: str
    reference: float
    model: float
    error: float
    tolerance: float
    unit: str
    kind: str = "abs"
    scale: float = 1.0       # what a "rel" error is divided by [unit]; 1.0 for "abs"
    point: str = ""          # the operating point (preset, gears, rpm) of an envelope row

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Row.kind: {self.kind!r} is not one of {KINDS}")

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)

    @property
    def verdict(self) -> str:
        return "pass" if self.passed else "FAIL"

    @property
    def error_unit(self) -> str:
        """The unit of ``error`` and ``tolerance``: the row's unit, or "" for "rel"."""
        return self.unit if self.kind == "abs" else ""

    def as_dict(self) -> dict:
        d = asdict(self)
        d["verdict"] = self.verdict
        return d


def _rel(check, quantity, reference, model, scale, tol, unit, point="") -> Row:
    """A "rel" row: error = |model - reference| / |scale|."""
    scale = abs(float(scale))
    err = abs(float(model) - float(reference)) / scale if scale else math.inf
    return Row(check, quantity, float(reference), float(model), err, tol, unit, "rel", scale,
               point)


def _abs(check, quantity, reference, model, tol, unit) -> Row:
    """An "abs" row: error = |model - reference| [unit]."""
    return Row(check, quantity, float(reference), float(model),
               abs(float(model) - float(reference)), tol, unit)


#: Tolerance of the 4-significant-digit comparisons: after rounding, two numbers are either
#: equal (error 0, or float round-off below 1e-12) or differ by at least 1e-4 relative.
SIG_TOL = 1e-12


def _phasing(p: EVVTParams, deg_s: float) -> float:
    """A carrier speed offset [deg/s] that phases as fast as ``deg_s`` does on Table 1's
    gears (k = 3): the same phase rate, 2 k x offset crank deg/s (eq. (5)), for any gear
    set, so every check's run stays clear of the end stops."""
    return deg_s * 3.0 / p.gears.k


def _per_s(n: int) -> str:
    return "1/s" if n == 1 else f"1/s^{n}"


def _sig(x: float, n: int = 4) -> float:
    return float(f"{x:.{n - 1}e}")


# -- eqs. (33), (34), (40): the preset reproduces the paper's printed numbers -------------
#: Largest deviation of eq. (40)'s printed 0/1 entries (A rows 2-4, B, D) from the
#: companion form: numpy.allclose's default atol.
SHAPE_TOL = 1e-8


def check_paper_transfer_functions(p: EVVTParams | None = None) -> list[Row]:
    """Ge (33), Gm (34) and the state-space plant (40) from the paper preset, against the
    coefficients the paper prints, one row per coefficient.  Reference: the printed number
    rounded to 4 significant digits; model: the preset's, rounded the same way; error:
    relative (0 = equal).  Ge and Gm are written as gain / (tau s + 1).  Eq. (40)'s printed
    zeros A[0,3] and C[0,0] are compared unrounded (A[0,3] absolute, C[0,0] relative to
    the printed C[0,1]), and its companion form (A rows 2-4, B, D) absolutely.  Units of
    (40): input carrier speed deg/s, output crank deg, B = [1, 0, 0, 0]."""
    p = paper() if p is None else p
    rows = []

    def sig_row(check, what, printed, ours, unit):
        a, b = _sig(printed), _sig(ours)
        rows.append(_rel(check, f"{what}, 4 sig. digits", a, b, a, SIG_TOL, unit))

    for check, sys, gain, tau, unit in (("eq. (33) Ge", analytic.Ge(p), 45.0, 0.2, "rad/s/V"),
                                        ("eq. (34) Gm", analytic.Gm(p), -5.0, 0.2, "rad/s/(N m)")):
        n = np.atleast_1d(np.squeeze(sys.num[0][0]))
        d = np.atleast_1d(np.squeeze(sys.den[0][0]))
        n, d = n / d[-1], d / d[-1]          # gain/(tau s + 1): divide by the constant term
        sig_row(check, "gain", gain, n[0], unit)
        sig_row(check, "time constant tau", tau, d[0], "s")
    ss = analytic.plant_ss(p)
    check = "eq. (40) plant"
    for j, printed in enumerate([-1455, -23023, -2250]):
        sig_row(check, f"A[0,{j}]", printed, ss.A[0][j], _per_s(j + 1))
    rows.append(_abs(check, "A[0,3] (printed 0)", 0.0, ss.A[0][3], SIG_TOL, "1/s^4"))
    rows.append(_rel(check, "C[0,0] (printed 0), relative to the printed C[0,1] = 8100",
                     0.0, ss.C[0][0], 8100.0, SIG_TOL, "-"))
    for j, printed in ((1, 8100), (2, 135130), (3, 13500)):
        sig_row(check, f"C[0,{j}]", printed, ss.C[0][j], _per_s(j))
    shape = np.concatenate([(ss.A[1:] - np.eye(4)[:3]).ravel(),
                            (ss.B.ravel() - [1, 0, 0, 0]), np.ravel(ss.D)])
    rows.append(_abs(check, "companion form: A rows 2-4, B, D, max |deviation|", 0.0,
                     float(np.max(np.abs(shape))), SHAPE_TOL, "-"))
    return rows


# -- eqs. (1) and (9): Willis and planet speeds from body angular velocities ---------------
def _body_wz(sim, name):
    m, d = sim.model, sim.data
    return float(d.cvel[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)][2])


def check_willis(rpms=(600.0, 3000.0, 6000.0), cam=(False, True), duration=0.2,
                 tol=1e-4, base: EVVTParams | None = None) -> list[Row]:
    """Eq. (1) Willis and eq. (9) planet relations evaluated on the bodies' angular
    velocities (mjData.cvel, world z) while phasing (command = ring speed + 20 deg/s).
    Reference 0, model the residual [rad/s] at the sample where |residual| / ring speed is
    largest; error: relative to the ring speed at that sample.  ``base``: the parameters
    (default the paper preset).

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
            w1 = w9 = (0.0, 0.0, 1.0)           # (|residual| / ring, residual, ring)
            n = sim.steps_in(duration)
            with sim.installed():
                for _ in range(n // 10):
                    sim.step(10)
                    wr, wc, ws = (_body_wz(sim, b) for b in ("ring", "carrier", "sun"))
                    res = float(kinematics.willis_residual(wr, wc, ws, g.sun_teeth,
                                                           g.ring_teeth))
                    w1 = max(w1, (abs(res) / abs(wr), res, wr))
                    for i in range(g.n_planets):
                        wp = _body_wz(sim, f"planet_{i}")
                        res = float(wp - kinematics.planet_speed(wc, ws, g.sun_teeth,
                                                                 g.planet_teeth))
                        w9 = max(w9, (abs(res) / abs(wr), res, wr))
            tag = f"{rpm:.0f} rpm, cam {'on' if c else 'off'}"
            for check, (_, res, wr) in (("eq. (1) Willis", w1), ("eq. (9) planet", w9)):
                rows.append(_rel(check, f"speed residual, rel. to ring speed, {tag}", 0.0, res,
                                 wr, tol, "rad/s"))
    return rows


# -- eqs. (3), (5): phase from the bodies vs phase integrated from shaft speeds ------------
def check_phase_integral(duration=10.0, rpm=1500.0, tol=1e-3,
                         base: EVVTParams | None = None) -> list[Row]:
    """Cam phase of the model (sun - ring, eq. (3)) against eq. (5) integrated from the
    carrier and ring speeds, with the cam load on, command = ring speed + 2 sin(pi t)
    deg/s.  The speeds are summed as MuJoCo integrates positions (semi-implicit Euler:
    q += dt v_new), so the difference is the gear meshes' compliance.  Reference: the
    integral; model: the bodies' phase; error: absolute [crank deg].  Measured: 6.8e-5
    crank deg (paper, 1500 rpm, 10 s); over the envelope (2 s) at most 7.4e-5 (bench,
    600 rpm); bar 1e-3."""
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
    return [_abs("eq. (5) phase integral", f"phase after {duration:g} s, cam load on", integ,
                 model, tol, "crank deg")]


def _step_dev(t, y, sys, amp):
    """The step response of ``sys`` to ``amp`` on ``t`` against ``y``: (time, analytic,
    ``y``) at the largest |y - analytic|, and the analytic final value."""
    resp = ct.forced_response(sys, T=t, U=np.full_like(t, amp))
    ya = np.asarray(resp.outputs).ravel()
    i = int(np.argmax(np.abs(y - ya)))
    return (float(t[i]), float(ya[i]), float(y[i])), float(ya[-1])


# -- eqs. (19), (20): open-loop steps with the governor off ---------------------------------
def check_open_loop_steps(duration=1.0, rpm=1500.0, tol=3e-3,
                          base: EVVTParams | None = None) -> list[Row]:
    """Governor off, cam profile off: a voltage step against Ge (19) and a load-torque step
    against Gm (20).  Reference: the analytic carrier speed deviation, model: the MuJoCo
    one, both at the time of their largest difference over the run; error: relative to
    the analytic final value.

    Measured (paper preset, dt 5e-5 s): 4.2e-5 for both.  That is the first-order error of
    MuJoCo's implicit back-EMF in voltage mode (the dcmotor's -K^2/R wc, integrated as
    implicit Euler on the carrier speed): a time constant longer by dt/2, a relative
    error of dt / (2 tau) / e = 4.5e-5 at the response's knee (tau = 0.205 s).  The
    steps themselves enter the first kick as the mean of the old and new input
    (:meth:`evvt_mj.simulator.Simulator.set_voltage`); applied whole, they added 8.3e-5
    (the row measured 1.25e-4, over the envelope at most 2.9e-4: bench, 6000 rpm).  Bar
    3e-3 (was 1 %, about 80x the model's error: a dropped oil film passed it).  The bar
    cannot see an error in B below about 0.3 %: :func:`check_reflected_damping` checks
    the dampers themselves."""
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
        (ti, ya, ym), final = _step_dev(tr.t_s, y, sys, amp)
        step = f"{amp:g} {'V' if 'Ge' in name else 'N m'}"
        rows.append(_rel(name, f"{step} step: speed change at worst t={ti:.3g} s, rel. to final {final:.3g}",
                         ya, ym, final, tol, "rad/s"))
    return rows


# -- governor loop T(s) and plant (40) --------------------------------------------------------
def check_governor_loop(duration=1.0, rpm=1500.0, amp_deg_s=2.0, tol_speed=4e-3,
                        tol_phase=1e-4, base: EVVTParams | None = None) -> list[Row]:
    """Governor (35) closed, cam off: a speed-command step of ``amp_deg_s`` against T(s)
    and the phase against (40).  Each row: analytic (reference) and MuJoCo (model) at the
    time of their largest difference over the run; error: the speed relative to the
    analytic final value, the phase absolute [crank deg].  Measured: T(s) 3.4e-4 (paper,
    1500 rpm; the envelope's largest too), (40) 6.1e-6 crank deg (envelope: 8.1e-6, paper
    24/72/24 at 6000 rpm); bars 4e-3 and 1e-4 crank deg (were 0.01 and 0.05)."""
    p = (paper() if base is None else base).replace(cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    w0 = sim.carrier_speed()
    ph0 = sim.phase_deg()
    tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + amp_deg_s, period_s=1e-3)
    y = np.degrees(tr.carrier_speed_rad_s - w0)
    (ts, sa, sm), final = _step_dev(tr.t_s, y, analytic.governor_loop(p), amp_deg_s)
    (tp, pa, pm), _ = _step_dev(tr.t_s, tr.phase_deg - ph0, analytic.plant_ss(p), amp_deg_s)
    step = f"{amp_deg_s:g} deg/s step"
    return [_rel("T(s) governor loop",
                 f"{step}: speed at worst t={ts:.3g} s, rel. to final {final:.3g}", sa, sm,
                 final, tol_speed, "deg/s"),
            _abs("eq. (40) plant", f"{step}: phase change at worst t={tp:.3g} s", pa, pm,
                 tol_phase, "crank deg")]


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
    paper gears and for sun 24 / ring 72 / planet 24 with 3 planets.  Reference: the
    formula; model: the mass matrix; error: relative to the formula.  Measured 1.2e-14 ..
    1.1e-13 (round-off; bar 1e-9, was 5e-3)."""
    rows = []
    for label, kw in _GEAR_CASES:
        p = paper(**kw)
        sim = Simulator(p)
        jm = reflected_inertia_from_model(sim)
        ja = analytic.reflected_inertia(p)
        rows.append(_rel("eq. (14) Jgears", f"mass matrix vs formula, {label}", ja, jm, ja, tol,
                         "kg m^2"))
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
    by are not.  Reference: the formula; model: the damping matrix; error: relative to the
    formula.  Measured at most 4e-16 (round-off); bar 1e-9.  A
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
        rows.append(_rel("eq. (16) B", f"dampers on the constrained motion vs formula, {label}",
                         ba, bm, ba, tol, "N m s/rad"))
    return rows


# -- eqs. (8), (10), (13)-(14): tooth forces ----------------------------------------------------------------
def check_tooth_forces(duration=0.3, tol=0.01, rpm: float | None = None,
                       base: EVVTParams | None = None, tol_exact=1e-13) -> list[Row]:
    """Tooth (constraint) forces against the free-body equations, oil off (the paper
    ignores friction), cam load on, while phasing: (8) on the sun, (10) on each planet and
    the reduced carrier load (13)-(14).  Each row, at the sample with the largest
    |residual|: reference the equation's right-hand side (inertia torque, plus k Tcam for
    (13)-(14)), model its left-hand side from the tooth forces [N m]; error: relative to
    that equation's scale over the run (max |Tcam| for (8), max |rp F_sp| for (10), max
    |right-hand side| for (13)-(14)).  (8) and (10) hold to round-off (measured 5.9e-16
    and 1.0e-15; envelope at most 6.5e-15): bar ``tol_exact`` 1e-13 (was 0.01).
    (13)-(14) leaves out the ring's tiny acceleration and the planets' own spin inertia
    terms the formula folds into Jgears: measured 2.7e-4 (paper, 1500 rpm), envelope at
    most 8.7e-4 (paper 24/72/24, 6000 rpm); bar ``tol`` 0.01."""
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
    # per equation: (max |lhs - rhs|, rhs, lhs) at the worst sample, and the scale
    res = {k: [(0.0, 0.0, 0.0), 0.0] for k in ("8", "10", "14")}

    def seen(k, lhs, rhs, scale):
        res[k] = [max(res[k][0], (abs(lhs - rhs), rhs, lhs)), max(res[k][1], abs(scale))]
    with sim.installed():
        for _ in range(sim.steps_in(duration) // 20):
            sim.step(20)
            f = sim.tooth_forces()                        # tangential [N], (sp, pr)
            tcam = sim.cam_torque()
            acc = d.qacc
            # (8): sum F_t rs - Tcam = Js dws/dt
            seen("8", rs * f[:, 0].sum() - tcam, js * acc[ix.sun_dof], tcam)
            # (10): (F_sp + F_pr) rp = Jp dwp/dt (absolute planet acceleration)
            for i, dof in enumerate(ix.planet_dof):
                seen("10", rp * (f[i, 0] + f[i, 1]), jp * (acc[ix.carrier_dof] + acc[dof]),
                     rp * f[i, 0])
            # (13)-(14): carrier load from the teeth = Jgears dwc/dt + k Tcam
            tload = -(-rs * f[:, 0].sum() + rr * f[:, 1].sum())
            ref = jgears * acc[ix.carrier_dof] + g.k * tcam
            seen("14", tload, ref, ref)
    names = {"8": ("eq. (8) sun", "torque: teeth - Tcam vs Js dws/dt", "max |Tcam|"),
             "10": ("eq. (10) planet", "torque: teeth vs Jp dwp/dt", "max |rp F_sp|"),
             "14": ("eqs. (13)-(14) carrier load", "teeth vs Jgears dwc/dt + k Tcam",
                    "max |Jgears dwc/dt + k Tcam|")}
    rows = []
    for k, ((_, rhs, lhs), scale) in res.items():
        check, what, of = names[k]
        rows.append(_rel(check, f"{what} at worst sample, rel. to {of} = {scale:.3g}", rhs, lhs,
                         scale, tol if k == "14" else tol_exact, "N m"))
    return rows


# -- timestep convergence -------------------------------------------------------------------------
def check_timestep_convergence(dt=None, duration=1.0, tol=5e-3, rpm: float | None = None,
                               base: EVVTParams | None = None) -> list[Row]:
    """Phase after a 1 s phasing run (cam load on, command ring + 4 deg/s, from 10 to about
    33 crank deg, clear of the end stops) at dt and dt/2; dt defaults to the paper
    preset's SolverParams.timestep (the default step, chosen by
    scripts/timestep_envelope.py over the whole operating envelope).
    Reference: the dt/2 run; model: the dt run; error: absolute [crank deg].  Measured
    3.7e-4 crank deg (paper, 1500 rpm); over the envelope at most 5.5e-4 (paper 24/72/24,
    1500 rpm); bar 5e-3 (was 0.01)."""
    p = paper() if base is None else base
    dt = p.solver.timestep if dt is None else dt
    out = []
    for h in (dt, dt / 2):
        sim = Simulator(p.replace(solver__timestep=h))
        sim.reset(phase_deg=10.0, rpm=rpm)
        tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + _phasing(p, 4.0))
        out.append(tr.phase_deg[-1])
    return [_abs("timestep convergence", f"phase after {duration:g} s, dt={dt:g} s vs dt/2",
                 out[1], out[0], tol, "crank deg")]


def check_mesh_violation(duration=0.5, tol=1e-6, rpm: float | None = None,
                         base: EVVTParams | None = None) -> list[Row]:
    """Largest gear-mesh equality violation [m of pitch arc] under the cam load while
    phasing: the measured bound behind the mesh solref/solimp choice.  Reference 0,
    model the violation; error: absolute [m].  Measured 5.4e-8 m (paper, 1500 rpm); over
    the envelope at most 2.7e-7 (bench, 600 rpm); bar 1e-6 (3.8x that worst point: the
    violation is the mesh constraint's softness, the same slip as the Willis rows')."""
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
    return [_abs("mesh compliance", "gear-mesh equality violation, max over run", 0.0, worst,
                 tol, "m")]


# -- beyond the paper: the belt drive's torsional mode ------------------------------------------
def belt_ringdown(p: EVVTParams, torque_nm: float = 1.0, duration=0.1, rpm=1500.0) -> dict:
    """The belt's twist (ring - crank drive [cam rad]) after a step of ``torque_nm`` [N m]
    loading the sun, governor on, cam profile off: its fitted natural frequency, damping
    ratio and level (:func:`evvt_mj.response.fit_ringdown`) over ``duration`` [s]."""
    from .response import fit_ringdown
    p = p.replace(cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=rpm)
    qr = sim.model.jnt_qposadr[sim.model.joint("ring").id]
    qd = sim.idx.drive_qpos
    sim.set_cam_torque_extra(torque_nm)
    n = sim.steps_in(duration)
    t, x = np.empty(n), np.empty(n)
    with sim.installed():
        for i in range(n):
            sim.step(1)
            t[i], x[i] = sim.time, sim.data.qpos[qr] - sim.data.qpos[qd]
    return fit_ringdown(t, x)


def check_belt_mode(stiffnesses=(500.0, 2000.0), damping=0.05, tol_freq=5e-3, tol_zeta=0.05,
                    tol_twist=3e-3) -> list[Row]:
    """A compliant belt (``belt.stiffness`` > 0, beyond the paper): the ring's torsional
    mode on the belt after a 1 N m load step on the sun, fitted from the model's twist,
    against :func:`evvt_mj.drivetrain.belt_mode` (the two-inertia formula from the gear
    set's hand kinematics, the dampers projected on the mode), and the twist's level
    against the static (nr/ns) T / k.  Paper preset, 1500 rpm, governor on.

    Measured (dt 5e-5 s): frequency 1.5e-4 (500 N m/rad) and 5.8e-4 (2000; the leapfrog's
    own (omega dt)^2 / 24 = 7e-4 at 2600 rad/s), damping ratio 1.7e-3 and 6.5e-3, twist
    3.4e-4 and 3.6e-4 (the governor's transient in the fit's level); bars 5e-3, 0.05 and
    3e-3."""
    rows = []
    for k in stiffnesses:
        p = paper(belt__stiffness=k, belt__damping=damping)
        mode = drivetrain.belt_mode(p)
        fit = belt_ringdown(p)
        g = p.gears
        static = g.ring_teeth / g.sun_teeth * 1.0 / k
        kk = f"belt {k:g} N m/rad, {damping:g} N m s/rad"
        rows += [_rel("belt mode", f"natural frequency, {kk}", mode["omega_rad_s"],
                      fit["omega_rad_s"], mode["omega_rad_s"], tol_freq, "rad/s"),
                 _rel("belt mode", f"damping ratio, {kk}", mode["zeta"], fit["zeta"],
                      mode["zeta"], tol_zeta, "-"),
                 _rel("belt twist", f"static twist under 1 N m on the sun, {kk}", static,
                      fit["offset"], static, tol_twist, "rad")]
    return rows


ALL_CHECKS = (check_paper_transfer_functions, check_willis, check_phase_integral,
              check_open_loop_steps, check_governor_loop, check_reflected_inertia,
              check_reflected_damping, check_tooth_forces, check_timestep_convergence,
              check_mesh_violation, check_belt_mode)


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
            out.append(_rel("eq. (14) Jgears", "mass matrix vs formula", ja, jm, ja, JGEARS_TOL,
                            "kg m^2"))
        for r in out:
            r.point = label
        rows += out
    return rows
