# evvt_mj.governor: the paper's speed governor (35) on MuJoCo's native DC motor.
"""Mapping of the voltage-mode speed governor (35) onto MuJoCo's ``dcmotor``.

The paper's drive applies the voltage V = Kmotor(s) e to the motor, e = u - wc the
carrier speed error [rad/s]; the motor torque is (K/R)(V - K wc) (eqs. (15)-(19) with
Lm = 0).  Write Kmotor = kp + ki/s + kd s/(tau s + 1) as

    V = kpv e + rest,   kpv = kp + kd/tau,   rest = ki I - (kd/tau) F,

with I = integral of e and F = e low-pass filtered by 1/(tau s + 1) (since
kd s/(tau s + 1) = (kd/tau)(1 - 1/(tau s + 1))).  MuJoCo's dcmotor controller with
inputs ``vel ff`` commands the torque tau_c = kdm (u_vel - wc) + ff and drives the
voltage v = (R/K) tau_c + K wc, clamped to +-Vmax.  Choosing

    kdm = (K/R)(kpv + K),   u_vel = kpv u / (kpv + K),   ff = (K/R) rest

gives tau_c = (K/R)(V - K wc), hence v = V exactly: the same voltage, and the same
saturation, as the paper's drive.

Time stepping.  The stiff part of the loop is the velocity gain kdm (kpv is about 6 V
per rad/s for (35): the carrier's fast pole lam = (kdm + B)/J near 1355 rad/s).  Left
to MuJoCo's implicitfast integrator alone it is implicit Euler, whose step factor
1/(1 + lam dt) differs from the exact exp(-lam dt) at first order in dt: that was what
limited the governor-loop check T(s) (0.55 % of the step at dt = 2.5e-5, 2.1 % at 1e-4;
the error of the I and F updates below was a tenth of it).  The gain is therefore
split, kdm = kdm_i + kdm_e: kdm_i stays in the dcmotor (implicit), kdm_e (u_vel - wc)
is added to ff by the C callback with wc at the start of the step (explicit).  For the
scalar mode J w' = -c w + f (c = kdm + B, B the mechanical damping, which MuJoCo also
treats implicitly) one step gives w1 = ((1 - x_e) w0 + dt f/J) / (1 + x_i) with
x_i = (kdm_i + B) dt/J, x_e = kdm_e dt/J; choosing

    x_i = (x - 1 + exp(-x)) / (1 - exp(-x)),   x = c dt / J,   x_e = x - x_i

makes it exactly the zero-order-hold solution w1 = exp(-x) w0 + (1 - exp(-x)) f/c (both
the decay and the response to a force held over the step; x_i -> x/2 as dt -> 0).  J and
B are the analytic carrier inertia and damping of eq. (16) (:mod:`evvt_mj.analytic`), so
the split is exact for the rigid gear train and close for the model's compliant meshes.
If B alone exceeds the implicit share (cold oil on a soft governor), kdm_i = 0.

I and F (time constants >= 10 ms) are advanced by the C control callback once per
physics step (trapezoidal error, the filter exactly for it), and the ff input held over
the coming step uses their values predicted at the step's midpoint, a second-order
hold instead of the first-order lag of their start values (evvt_mj/_native.c).
"""
from __future__ import annotations

from dataclasses import dataclass

import math

from .analytic import mechanical_damping, total_inertia
from .params import EVVTParams

__all__ = ["MotorController", "motor_controller", "implicit_share", "hold_integral"]

CTRL_VEL_FF = 2 | 4     # dcmotor input signature bits: pos 1, vel 2, ff 4, voltage 8
CTRL_VOLTAGE = 8


@dataclass(frozen=True)
class MotorController:
    """dcmotor settings and callback gains realising (35) for one parameter set."""

    controller: tuple     # dcmotor "kp ki kd slewmax Imax Vmax" (torque space); kd = kdm_i
    ctrlspec: int         # input signature bits
    kpv: float            # kp + kd/tau [V per rad/s]
    vel_frac: float       # u_vel / u
    ff_gain: float        # K/R [N m per V]
    explicit_gain: float = 0.0   # kdm_e [N m s/rad], applied by the callback through ff


def implicit_share(x: float) -> float:
    """x_i of the module docstring: the implicit share of a damping whose step number is
    x = c dt / J, so that implicit x_i plus explicit x - x_i is the exact step."""
    if x < 1e-3:
        return x / 2.0 + x * x / 12.0 - x ** 4 / 720.0   # series; the closed form cancels
    ex = math.exp(-x)
    return (x - 1.0 + ex) / (1.0 - ex)


def motor_controller(p: EVVTParams) -> MotorController:
    """The dcmotor configuration for ``p`` (see the module docstring for the proof and
    for the implicit / explicit split of the velocity gain at ``p.solver.timestep``)."""
    K, R = p.motor.torque_constant, p.motor.resistance
    g = p.governor
    if not g.enabled:
        return MotorController((0.0,) * 6, CTRL_VOLTAGE, 0.0, 0.0, K / R)
    kpv = g.kp + g.kd / g.derivative_tau
    kdm = K / R * (kpv + K)
    J, B, dt = total_inertia(p), mechanical_damping(p), p.solver.timestep
    c = kdm + B
    kdm_i = min(kdm, max(0.0, implicit_share(c * dt / J) * J / dt - B))
    vmax = p.motor.drive_voltage_limit(p.engine.rpm * math.pi / 60.0)   # at engine.rpm
    return MotorController((0.0, 0.0, kdm_i, 0.0, 0.0, vmax), CTRL_VEL_FF,
                           kpv, kpv / (kpv + K), K / R, kdm - kdm_i)


def hold_integral(p: EVVTParams, carrier_speed: float, load_torque: float) -> float:
    """Governor integral state [rad] that holds ``carrier_speed`` [rad/s] against a
    steady cam torque ``load_torque`` [N m] with zero speed error:
    ki I = V = K wc + (R/K)(B wc + k T), B the motor bearings' damping (the oil films
    see no relative motion while the phase is held)."""
    K, R = p.motor.torque_constant, p.motor.resistance
    v = K * carrier_speed + R / K * (p.motor.damping * carrier_speed + p.gears.k * load_torque)
    if p.governor.ki == 0:
        return 0.0
    return v / p.governor.ki
