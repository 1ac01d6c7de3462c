# evvt_mj.validate.losses: the lossy meshes (gears.mesh_efficiency, beyond the paper).
"""The meshes' losses (Modelica's ``LossyGear`` per mesh, evvt_mj/mjmodel/csrc/losses.c ``evvt_mesh_loss()``)
against :mod:`evvt_mj.physics.losses`' basic-ratio formulas: the motor torque that moves the
phase at a constant rate against a constant sun load, the power balance, and the stiction
band of a held phase.

Every run: paper preset, cam profile off and a constant load on the sun
(:meth:`~evvt_mj.sim.simulator.Simulator.set_cam_torque_extra`), governor off: the motor at a
constant voltage is a torque source with its back-EMF damping, so the speeds settle to a
steady state (time constant J / (K^2 / R) = 0.22 s) and nothing in the loop is still
moving when the run is measured.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..mjmodel.meshloss import LOSS_TENDON
from ..params.groups import EVVTParams
from ..params.presets import paper
from ..physics import losses
from ..sim.simulator import Simulator
from .rows import Row, _abs, _rel

__all__ = [
    "lossy_params",
    "steady_phasing",
    "breakaway_formula",
    "breakaway_load",
    "hold_creep",
    "check_lossy_torque",
    "check_lossy_power_balance",
    "check_lossy_stiction",
]

#: The constant load on the sun in these runs [N m] (the paper preset's mean cam friction).
LOAD_NM = 1.0


_FRICTION = mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON


def _fixed_tendon_row(m: mujoco.MjModel, name: str) -> np.ndarray:
    """A fixed tendon's (constant) Jacobian row [m/rad]: its joints' coefficients."""
    t = m.tendon(name).id
    row = np.zeros(m.nv)
    for w in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
        row[m.jnt_dofadr[m.wrap_objid[w]]] += m.wrap_prm[w]
    return row


def lossy_params(eta: float, dampers: bool = True) -> EVVTParams:
    """The paper preset with mesh efficiency ``eta``, cam profile and governor off;
    ``dampers`` False: the oil films and the motor bearing's damping off too (the motor
    torque is then the gear set's carrier torque alone)."""
    p = paper(gears__mesh_efficiency=eta, cam__enabled=False, governor__enabled=False)
    return p if dampers else p.replace(oil__enabled=False, motor__damping=0.0)


def _voltage(sim: Simulator, carrier_speed: float, torque: float) -> float:
    """Terminal voltage [V] for a motor torque ``torque`` [N m] on top of its bearing's
    damping at ``carrier_speed`` [rad/s]: V = K w + (R/K)(T + B w)."""
    mo = sim.params.motor
    K, R = mo.torque_constant, mo.resistance
    return K * carrier_speed + R / K * (torque + mo.damping * carrier_speed)


def steady_phasing(
    p: EVVTParams,
    phase_rate_deg_s: float,
    rpm: float = 1500.0,
    load_nm: float = LOAD_NM,
    settle_s: float = 2.5,
    window_s: float = 0.3,
) -> dict:
    """Phase at a constant rate against a constant sun load, and measure the steady state.

    The motor's voltage is set for :func:`evvt_mj.physics.losses.lossy_carrier_torque` at the
    carrier speed that phases at ``phase_rate_deg_s`` [crank deg/s] (> 0 advancing; the
    model settles where its own torque balance puts it); after ``settle_s`` every physics
    step of ``window_s`` is accounted for.  The powers use the step's forces (those of its
    own mj_forward) and the mean of the speeds before and after it, v = (v_k + v_k+1) / 2:
    with MuJoCo's constant mass matrix here (coaxial shafts, planets on pins at their centres
    of mass) the kinetic energy then changes by exactly the sum of the forces' work.  The
    actuators' torques are as MuJoCo integrates them (implicitfast): the ring's velocity
    servo and the motor's back-EMF at the speed after the step, i.e. their reported force
    plus dt (d tau / d v) a_k.

    Returns
    -------
    dict
        ``motor_torque_nm`` mean motor torque (actuator force) [N m]; ``sun_torque_nm``
        mean external torque on the sun (the load and the sun's oil film, not the meshes')
        [N m]; ``sun_speed_cf`` mean w_s - w_c [rad/s]; ``phase_rate_deg_s`` the phase's mean
        rate [crank deg/s]; energies over the window [J]: ``input`` (motor and ring drive),
        ``output`` (into the sun load), ``dampers`` (the oil films' and bearings'
        dissipation), ``dke`` (kinetic energy gained), ``dpe`` (energy stored in the springs
        of elastic meshes: minus their work), ``loss`` = input - output - dampers - dke - dpe
        (the balance's mesh loss), ``expected`` (the integral of
        :func:`evvt_mj.physics.losses.mesh_loss_power` over
        the steps), ``friction`` (the friction rows' own dissipation).
    """
    g = p.gears
    sim = Simulator(p)
    span = phase_rate_deg_s * (settle_s + window_s)
    start = 0.5 * (g.phasing_range_deg - span)
    if not 0.0 < start < g.phasing_range_deg or not 0 < start + span < g.phasing_range_deg:
        raise ValueError(
            f"phase_rate_deg_s = {phase_rate_deg_s!r}: the run would sweep "
            f"{span:.3g} crank deg, more than the phasing range"
        )
    sim.reset(phase_deg=start, rpm=rpm)
    sim.set_cam_torque_extra(load_nm)
    wc = sim.ring_speed() + math.radians(phase_rate_deg_s / (2 * g.k))  # (5): 2 k crank deg
    tc = losses.lossy_carrier_torque(p, -load_nm, phase_rate_deg_s)
    sim.set_voltage(_voltage(sim, wc, tc))
    m, d, ix = sim.model, sim.data, sim.idx
    dt = float(m.opt.timestep)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    mo = p.motor
    dtau = np.zeros(m.nv)  # d tau / d v of the actuators MuJoCo integrates implicitly
    dtau[ix.ring_dof] = float(m.actuator_biasprm[m.actuator("ring_drive").id, 2])  # -kv
    dtau[ix.carrier_dof] = -(mo.torque_constant**2) / mo.resistance  # back-EMF
    jac = {int(m.tendon(t).id): _fixed_tendon_row(m, t) for t in LOSS_TENDON.values()}
    e = dict.fromkeys(("input", "output", "dampers", "dpe"), 0.0)
    n = sim.steps_in(window_s)
    with sim.installed():
        sim.step(sim.steps_in(settle_s))
        ke0 = 0.5 * d.qvel @ M @ d.qvel
        ph0, t0 = sim.phase_deg(), sim.time
        # qfrc_passive: the C dampers (and MuJoCo's springs: elastic meshes), qfrc_spring
        qv, qa, qp, qs, qx = (
            d.qvel,
            d.qfrc_actuator,
            d.qfrc_passive,
            d.qfrc_spring,
            d.qfrc_applied,
        )
        rows, jrows = None, None
        w = np.zeros((n, 4))  # per step: motor torque, sun torque, w_s - w_c, friction power
        for i in range(n):
            v0 = qv.copy()
            mujoco.mj_step(m, d)  # the forces below are this step's
            v = 0.5 * (v0 + qv)
            e["input"] += dt * ((qa + dtau * (qv - v0)) @ v)
            e["output"] -= dt * (qx @ v)
            e["dampers"] -= dt * ((qp - qs) @ v)
            e["dpe"] -= dt * (qs @ v)
            if rows is None or len(d.efc_type) != len(rows[0]):
                typ, oid = np.array(d.efc_type), np.array(d.efc_id)
                sel = [r for r in range(len(typ)) if typ[r] == _FRICTION and int(oid[r]) in jac]
                rows = (typ, np.array(sel))
                jrows = np.array([jac[int(oid[r])] for r in sel])
            w[i] = (
                d.actuator_force[ix.motor_id],
                qx[ix.sun_dof] + qp[ix.sun_dof] - qs[ix.sun_dof],
                v[ix.sun_dof] - v[ix.carrier_dof],
                d.efc_force[rows[1]] @ (jrows @ v),
            )
        e["friction"] = -dt * float(w[:, 3].sum())
        e["expected"] = dt * sum(losses.mesh_loss_power(p, a, b) for a, b in w[:, 1:3])
        tm, ts, wsc = w[:, 0], w[:, 1], w[:, 2]
        mujoco.mj_forward(m, d)
        sim.check(t0, n)
        ke1 = 0.5 * d.qvel @ M @ d.qvel
        rate = (sim.phase_deg() - ph0) / (sim.time - t0)
    e["dke"] = ke1 - ke0
    e["loss"] = e["input"] - e["output"] - e["dampers"] - e["dke"] - e["dpe"]
    return {
        "motor_torque_nm": float(np.mean(tm)),
        "sun_torque_nm": float(np.mean(ts)),
        "sun_speed_cf": float(np.mean(wsc)),
        "phase_rate_deg_s": rate,
        **e,
    }


def _held(p: EVVTParams, load_nm: float, rpm: float, motor_torque_nm: float) -> Simulator:
    """A simulator held at mid-range phase, the motor's voltage set for
    ``motor_torque_nm`` at ring speed and ``load_nm`` on the sun from now on."""
    sim = Simulator(p)
    sim.reset(rpm=rpm)
    sim.set_voltage(_voltage(sim, sim.ring_speed(), motor_torque_nm))
    sim.set_cam_torque_extra(load_nm)
    return sim


def breakaway_formula(p: EVVTParams, motor_torque_nm: float, direction: float) -> float:
    """The sun load [N m] at which a phase held by a constant motor torque starts to move
    in ``direction`` (> 0 advancing): Tc = lossy_carrier_torque(p, -L, direction) solved
    for L (Tc is linear in the load): advancing below L = Tc / (1 + nr / (ns eta0)),
    retarding above L = Tc / (1 + eta0 nr / ns); between them the phase sticks."""
    return motor_torque_nm / losses.lossy_carrier_torque(p, -1.0, direction)


def breakaway_load(
    p: EVVTParams,
    direction: float,
    rpm: float = 1500.0,
    motor_torque_nm: float | None = None,
    hold_s: float = 0.1,
    moving_deg_s: float = 0.05,
    iterations: int = 14,
) -> float:
    """The sun load [N m] at which the held phase breaks away in ``direction`` (> 0
    advancing), found by bisection: a load moves the phase when, ``hold_s`` [s] after it
    is applied, the phase goes that way faster than ``moving_deg_s`` [crank deg/s] over the
    next ``hold_s``.  (A rate, not a distance: near the edge a stuck phase first gives a
    little when the load steps on (the friction bounds follow the tooth forces a step
    late), then creeps, far slower than ``moving_deg_s`` (:func:`hold_creep`), while past
    it the phase slides at the speed where the back-EMF takes up the excess torque:
    0.05 crank deg/s is 2.6e-5 N m past the edge.)  The motor holds ``motor_torque_nm``
    (default the lossless hold k x LOAD_NM); the bracket is the lossless hold (sticks) and
    the formula's edge pushed out by a fifth of the band."""
    g = p.gears
    tc = g.k * LOAD_NM if motor_torque_nm is None else motor_torque_nm
    edge = breakaway_formula(p, tc, direction)
    stick = tc / g.k
    move = edge + 0.2 * (edge - stick)

    def moves(load):
        sim = _held(p, load, rpm, tc)
        sim.advance(hold_s)
        ph0 = sim.phase_deg()
        sim.advance(hold_s)
        return (sim.phase_deg() - ph0) / hold_s * math.copysign(1.0, direction) > moving_deg_s

    if moves(stick) or not moves(move):
        raise RuntimeError(
            f"breakaway_load: the bracket {stick:g} .. {move:g} N m does not bracket the breakaway"
        )
    for _ in range(iterations):
        mid = 0.5 * (stick + move)
        if moves(mid):
            move = mid
        else:
            stick = mid
    return 0.5 * (stick + move)


def hold_creep(
    p: EVVTParams,
    direction: float,
    fraction: float = 0.9,
    rpm: float = 1500.0,
    settle_s: float = 0.1,
    window_s: float = 0.4,
) -> float:
    """The held phase's creep [crank deg/s] under a steady sun load ``fraction`` of the way
    from the lossless hold to the breakaway load in ``direction``: its mean rate over
    ``window_s`` after ``settle_s``.  MuJoCo's dry friction is soft (the friction row's
    force is -(J a - aref) / R in its sticking zone, aref = -b v): a stuck row under force
    f slips at R f / b (see :data:`evvt_mj.mjmodel.meshloss.LOSS_INVWEIGHT_SCALE`)."""
    g = p.gears
    tc = g.k * LOAD_NM
    hold = tc / g.k
    load = hold + fraction * (breakaway_formula(p, tc, direction) - hold)
    sim = _held(p, load, rpm, tc)
    sim.advance(settle_s)
    ph0, t0 = sim.phase_deg(), sim.time
    sim.advance(window_s)
    return (sim.phase_deg() - ph0) / (sim.time - t0)


_DIRS = (
    (1.0, "advancing (the motor drives the train)"),
    (-1.0, "retarding (the sun load drives the train)"),
)


def check_lossy_torque(etas=(0.97, 0.8), rate_deg_s=10.0, tol=5e-7) -> list[Row]:
    """The motor torque that phases at a constant rate against a constant 1 N m sun load,
    oil films and motor bearing damping off, against the basic-ratio formula
    :func:`evvt_mj.physics.losses.lossy_carrier_torque` (Tc = -Ts (1 + eta0^(+-1) nr/ns)), for
    each mesh efficiency, advancing and retarding at ``rate_deg_s`` crank deg/s
    (1500 rpm).  Error: relative to the formula, what is left of the speed transient
    after 2.5 s (:func:`steady_phasing`'s ``settle_s``); bar 5e-7."""
    rows = []
    for eta in etas:
        p = lossy_params(eta, dampers=False)
        for d, what in _DIRS:
            r = steady_phasing(p, d * rate_deg_s, rpm=1500.0)
            ref = losses.lossy_carrier_torque(p, r["sun_torque_nm"], d)
            rows.append(
                _rel(
                    "mesh losses: torque",
                    f"motor torque, eta {eta:g}, {what}, "
                    f"{r['phase_rate_deg_s']:.3g} crank deg/s, sun load "
                    f"{-r['sun_torque_nm']:.3g} N m",
                    ref,
                    r["motor_torque_nm"],
                    ref,
                    tol,
                    "N m",
                )
            )
    return rows


def check_lossy_power_balance(etas=(0.97, 0.8), rate_deg_s=10.0, rpm=300.0, tol=1e-3) -> list[Row]:
    """The power balance of the lossy meshes, with the oil films and bearings on: over 0.3 s of
    steady phasing against a 1 N m sun load, input (motor and ring drive) - output (into
    the sun load) - the dampers' dissipation - the kinetic energy gained (the mesh loss
    the balance leaves) against the LossyGear loss, the integral of
    :func:`evvt_mj.physics.losses.mesh_loss_power` ((1 - eta0) of the driving end's
    carrier-frame power), each efficiency, advancing and retarding (both directions of
    the carrier-frame power flow).  Error: relative to the expected loss.  At 300 rpm: the
    ring drive's kinetic energy (1000 kg m^2 at half crank speed, 1.2e5 J here, 3e6 J at
    1500 rpm) enters the balance to round-off, its velocity's last bit worth J w ulp(w)
    per step, which grows as w^2 (at 1500 rpm it would exceed the bar).  The friction
    rows' own dissipation (not used here) misses the expected loss by the little power
    the planet pins' oil films take between the two meshes.  Bar 1e-3: a balance off by
    1 % fails it ten times over."""
    rows = []
    for eta in etas:
        p = lossy_params(eta, dampers=True)
        for d, what in _DIRS:
            r = steady_phasing(p, d * rate_deg_s, rpm=rpm)
            rows.append(
                _rel(
                    "mesh losses: power balance",
                    f"input - output - dampers - dKE vs (1 - eta0) x driving "
                    f"carrier-frame power, eta {eta:g}, {what}, {rpm:g} rpm",
                    r["expected"],
                    r["loss"],
                    r["expected"],
                    tol,
                    "J",
                )
            )
    return rows


def check_lossy_stiction(etas=(0.97, 0.8), tol=1e-3, tol_creep=1e-3) -> list[Row]:
    """A held phase sticks: the motor holds the lossless 3 N m (k x 1 N m) at 1500 rpm,
    oil off, and the sun load breaks the phase away only past the stiction band's edges,
    advancing below Tc / (1 + nr / (ns eta0)), retarding above Tc / (1 + eta0 nr / ns)
    (:func:`breakaway_formula`); inside the band it creeps only by MuJoCo's soft friction
    (:func:`hold_creep`, 90 % of the way to each edge).  Errors: the breakaway load
    relative to the formula; the creep rate [crank deg/s] against 0 (past the edge the
    phase slides at tenths to tens of crank deg/s, and a lossless model under the same
    imbalance runs away).  The breakaway's error is the bisection's resolution.  Bars
    1e-3 (breakaway) and 1e-3 crank deg/s (creep)."""
    rows = []
    for eta in etas:
        p = lossy_params(eta, dampers=False)
        tc = p.gears.k * LOAD_NM
        for d, what in _DIRS:
            ref = breakaway_formula(p, tc, d)
            rows.append(
                _rel(
                    "mesh losses: stiction",
                    f"breakaway sun load, eta {eta:g}, "
                    f"{what.split(' (')[0]}, motor holding {tc:g} N m",
                    ref,
                    breakaway_load(p, d, motor_torque_nm=tc),
                    ref,
                    tol,
                    "N m",
                )
            )
            rows.append(
                _abs(
                    "mesh losses: stiction",
                    f"creep of the held phase, eta {eta:g}, "
                    f"load 90 % of the way to the {what.split(' (')[0]} edge",
                    0.0,
                    abs(hold_creep(p, d)),
                    tol_creep,
                    "crank deg/s",
                )
            )
    return rows
