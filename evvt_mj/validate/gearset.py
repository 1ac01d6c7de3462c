# evvt_mj.validate.gearset: the gear set's kinematics, inertia, dampers and tooth forces.
"""Eqs. (1), (9) (Willis, planet), (3)-(5) (phase integral), (14) (Jgears), (16) (B),
(8), (10), (13)-(14) (tooth forces) and the meshes' compliance."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..params.groups import EVVTParams
from ..params.presets import paper
from ..physics import analytic, kinematics
from ..physics.gearset import sun_inertia
from ..sim.simulator import Simulator
from .rows import Row, _abs, _phasing, _rel

__all__ = [
    "check_willis",
    "check_phase_integral",
    "check_reflected_inertia",
    "check_reflected_damping",
    "check_tooth_forces",
    "check_mesh_violation",
    "reflected_inertia_from_model",
    "reflected_damping_from_model",
    "JGEARS_TOL",
]


# -- eqs. (1) and (9): Willis and planet speeds from body angular velocities ---------------
def _body_wz(sim, name):
    m, d = sim.model, sim.data
    return float(d.cvel[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)][2])


def check_willis(
    rpms=(600.0, 3000.0, 6000.0),
    cam=(False, True),
    duration=0.2,
    tol=1e-5,
    base: EVVTParams | None = None,
) -> list[Row]:
    """Eq. (1) Willis and eq. (9) planet relations evaluated on the bodies' angular
    velocities (mjData.cvel, world z) while phasing (command = ring speed + 20 deg/s).
    Reference 0, model the residual [rad/s] at the sample where |residual| / ring speed is
    largest; error: relative to the ring speed at that sample.  ``base``: the parameters
    (default the paper preset).

    With the cam load on, the residual is the gear meshes' soft-constraint slip under the
    cam load's preload steps (solref 2 dt, MuJoCo's floor), proportional to dt and
    largest at low rpm, and to the mesh rows' regulariser, which the compiled model makes
    100 times smaller than MJCF can (:data:`evvt_mj.mjmodel.build.MESH_INVWEIGHT_SCALE`).
    A wrong gear ratio shows as a residual of the order of the ratio's error itself."""
    rows = []
    base = paper() if base is None else base
    for c in cam:
        p = base.replace(cam__enabled=c)
        sim = Simulator(p)
        g = p.gears
        for rpm in rpms:
            sim.reset(phase_deg=10.0, rpm=rpm)
            sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
            w1 = w9 = (0.0, 0.0, 1.0)  # (|residual| / ring, residual, ring)
            n = sim.steps_in(duration)
            with sim.installed():
                for _ in range(n // 10):
                    sim.step(10)
                    wr, wc, ws = (_body_wz(sim, b) for b in ("ring", "carrier", "sun"))
                    res = float(kinematics.willis_residual(wr, wc, ws, g.sun_teeth, g.ring_teeth))
                    w1 = max(w1, (abs(res) / abs(wr), res, wr))
                    for i in range(g.n_planets):
                        wp = _body_wz(sim, f"planet_{i}")
                        res = float(
                            wp - kinematics.planet_speed(wc, ws, g.sun_teeth, g.planet_teeth)
                        )
                        w9 = max(w9, (abs(res) / abs(wr), res, wr))
            tag = f"{rpm:.0f} rpm, cam {'on' if c else 'off'}"
            for check, (_, res, wr) in (("eq. (1) Willis", w1), ("eq. (9) planet", w9)):
                rows.append(
                    _rel(
                        check,
                        f"speed residual, rel. to ring speed, {tag}",
                        0.0,
                        res,
                        wr,
                        tol,
                        "rad/s",
                    )
                )
    return rows


# -- eqs. (3), (5): phase from the bodies vs phase integrated from shaft speeds ------------
def check_phase_integral(
    duration=10.0, rpm=1500.0, tol=1e-3, base: EVVTParams | None = None
) -> list[Row]:
    """Cam phase of the model (sun - ring, eq. (3)) against eq. (5) integrated from the
    carrier and ring speeds, with the cam load on, command = ring speed + 2 sin(pi t)
    deg/s.  The speeds are summed as MuJoCo integrates positions (semi-implicit Euler:
    q += dt v_new), so the difference is the gear meshes' compliance.  Reference: the
    integral; model: the bodies' phase; error: absolute [crank deg].  Bar 1e-3 crank
    deg."""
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
        for _ in range(n // k):
            sim.set_command(wr0 + 2.0 * math.sin(math.pi * d.time))
            for _ in range(k):
                mujoco.mj_step(sim.model, d)
                rate += d.qvel[ix.carrier_dof] - d.qvel[ix.ring_dof]
        mujoco.mj_forward(sim.model, d)
    integ = phase0 + gain * dt * rate
    model = sim.phase_deg()
    return [
        _abs(
            "eq. (5) phase integral",
            f"phase after {duration:g} s, cam load on",
            integ,
            model,
            tol,
            "crank deg",
        )
    ]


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
#: constrained motion against the formula), so the error is float round-off, far below.
JGEARS_TOL = 1e-9

_GEAR_CASES = (
    ("paper 30/60/15, 3 planets", {}),
    (
        "24/72/24, 3 planets",
        dict(gears__sun_teeth=24, gears__ring_teeth=72, gears__planet_teeth=24, gears__n_planets=3),
    ),
    ("paper 30/60/15, 1 planet", dict(gears__n_planets=1)),
)


def check_reflected_inertia(tol=JGEARS_TOL) -> list[Row]:
    """Jgears of eq. (14) from the model's mass matrix vs the analytic formula, for the
    paper gears and for sun 24 / ring 72 / planet 24 with 3 planets.  Reference: the
    formula; model: the mass matrix; error: relative to the formula, round-off; bar
    :data:`JGEARS_TOL`."""
    rows = []
    for label, kw in _GEAR_CASES:
        p = paper(**kw)
        sim = Simulator(p)
        jm = reflected_inertia_from_model(sim)
        ja = analytic.reflected_inertia(p)
        rows.append(
            _rel("eq. (14) Jgears", f"mass matrix vs formula, {label}", ja, jm, ja, tol, "kg m^2")
        )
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
    :func:`evvt_mj.physics.analytic.mechanical_damping`, for the gear sets of
    :func:`check_reflected_inertia` (paper preset) and the bench preset at -20 C.  The
    coefficients of each film are shared (:func:`evvt_mj.physics.oil.gear_set_damping`; a hand
    Petroff calculation in tests/test_oil.py checks them), the ratios they are reflected
    by are not.  Reference: the formula; model: the damping matrix; error: relative to the
    formula, round-off; bar 1e-9.  This check sees a single film: one left out (the
    carrier bearing's is 3.5e-4 of the carrier's B + K^2/R) moves the open-loop steps by
    less than their bar."""
    from ..params.presets import bench

    rows = []
    cases = [(label, paper(**kw)) for label, kw in _GEAR_CASES]
    cases.append(("bench, 5W-20 at -20 C", bench(oil__temperature_c=-20.0)))
    for label, p in cases:
        sim = Simulator(p)
        bm = reflected_damping_from_model(sim)
        ba = analytic.mechanical_damping(p)
        rows.append(
            _rel(
                "eq. (16) B",
                f"dampers on the constrained motion vs formula, {label}",
                ba,
                bm,
                ba,
                tol,
                "N m s/rad",
            )
        )
    return rows


# -- eqs. (8), (10), (13)-(14): tooth forces ----------------------------------------------------------------
def check_tooth_forces(
    duration=0.3,
    tol=0.01,
    rpm: float | None = None,
    base: EVVTParams | None = None,
    tol_exact=1e-11,
) -> list[Row]:
    """Tooth (constraint) forces against the free-body equations, oil off (the paper
    ignores friction), cam load on, while phasing: (8) on the sun, (10) on each planet and
    the reduced carrier load (13)-(14).  Each row, at the sample with the largest
    |residual|: reference the equation's right-hand side (inertia torque, plus k Tcam for
    (13)-(14)), model its left-hand side from the tooth forces [N m]; error: relative to
    that equation's scale over the run (max |Tcam| for (8), max |rp F_sp| for (10), max
    |right-hand side| for (13)-(14)).  (8) and (10) hold to round-off: bar ``tol_exact``
    1e-11, round-off of a constraint solve whose mesh rows are stiffened
    (:data:`evvt_mj.mjmodel.build.MESH_INVWEIGHT_SCALE`: their regulariser 100 times
    smaller, the solve's round-off larger by as much).  (13)-(14) leaves out the ring's
    tiny acceleration and the planets' own spin inertia terms the formula folds into
    Jgears: bar ``tol`` 0.01."""
    p = (paper() if base is None else base).replace(oil__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
    g = p.gears
    rs, rp, rr = g.sun_radius, g.planet_radius, g.ring_radius
    js = sun_inertia(p)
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
            f = sim.tooth_forces()  # tangential [N], (sp, pr)
            tcam = sim.cam_torque()
            acc = d.qacc
            # (8): sum F_t rs - Tcam = Js dws/dt
            seen("8", rs * f[:, 0].sum() - tcam, js * acc[ix.sun_dof], tcam)
            # (10): (F_sp + F_pr) rp = Jp dwp/dt (absolute planet acceleration)
            for i, dof in enumerate(ix.planet_dof):
                seen(
                    "10",
                    rp * (f[i, 0] + f[i, 1]),
                    jp * (acc[ix.carrier_dof] + acc[dof]),
                    rp * f[i, 0],
                )
            # (13)-(14): carrier load from the teeth = Jgears dwc/dt + k Tcam
            tload = -(-rs * f[:, 0].sum() + rr * f[:, 1].sum())
            ref = jgears * acc[ix.carrier_dof] + g.k * tcam
            seen("14", tload, ref, ref)
    names = {
        "8": ("eq. (8) sun", "torque: teeth - Tcam vs Js dws/dt", "max |Tcam|"),
        "10": ("eq. (10) planet", "torque: teeth vs Jp dwp/dt", "max |rp F_sp|"),
        "14": (
            "eqs. (13)-(14) carrier load",
            "teeth vs Jgears dwc/dt + k Tcam",
            "max |Jgears dwc/dt + k Tcam|",
        ),
    }
    rows = []
    for k, ((_, rhs, lhs), scale) in res.items():
        check, what, of = names[k]
        rows.append(
            _rel(
                check,
                f"{what} at worst sample, rel. to {of} = {scale:.3g}",
                rhs,
                lhs,
                scale,
                tol if k == "14" else tol_exact,
                "N m",
            )
        )
    return rows


def check_mesh_violation(
    duration=0.5, tol=1e-7, rpm: float | None = None, base: EVVTParams | None = None
) -> list[Row]:
    """Largest gear-mesh equality violation [m of pitch arc] under the cam load while
    phasing: the bound behind the mesh solref/solimp choice.  Reference 0, model the
    violation; error: absolute [m].  Bar 1e-7 m, about ten times the envelope's worst
    point at the default step: the violation is the mesh constraint's softness (its rows
    stiffened, :data:`evvt_mj.mjmodel.build.MESH_INVWEIGHT_SCALE`), the same slip as the
    Willis rows'."""
    p = paper() if base is None else base
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s() + _phasing(p, 20.0))
    d = sim.data
    worst = 0.0
    with sim.installed():
        for _ in range(sim.steps_in(duration) // 5):
            sim.step(5)
            eq = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
            worst = max(worst, float(np.max(np.abs(d.efc_pos[: d.nefc][eq]))))
    return [
        _abs("mesh compliance", "gear-mesh equality violation, max over run", 0.0, worst, tol, "m")
    ]
