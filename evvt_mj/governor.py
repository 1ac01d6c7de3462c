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
saturation, as the paper's drive.  The stiff part of the loop (kpv, about 6 V per
rad/s for (35)) is then a velocity-dependent actuator force that MuJoCo's implicitfast
integrator treats implicitly; only I and F (time constants >= 10 ms) are advanced by
the C control callback, once per physics step (evvt_mj/_native.c).
"""
from __future__ import annotations

from dataclasses import dataclass

from .params import EVVTParams

__all__ = ["MotorController", "motor_controller", "hold_integral"]

CTRL_VEL_FF = 2 | 4     # dcmotor input signature bits: pos 1, vel 2, ff 4, voltage 8
CTRL_VOLTAGE = 8


@dataclass(frozen=True)
class MotorController:
    """dcmotor settings and callback gains realising (35) for one parameter set."""

    controller: tuple     # dcmotor "kp ki kd slewmax Imax Vmax" (torque space)
    ctrlspec: int         # input signature bits
    kpv: float            # kp + kd/tau [V per rad/s]
    vel_frac: float       # u_vel / u
    ff_gain: float        # K/R [N m per V]


def motor_controller(p: EVVTParams) -> MotorController:
    """The dcmotor configuration for ``p`` (see the module docstring for the proof)."""
    K, R = p.motor.torque_constant, p.motor.resistance
    g = p.governor
    if not g.enabled:
        return MotorController((0.0,) * 6, CTRL_VOLTAGE, 0.0, 0.0, K / R)
    kpv = g.kp + g.kd / g.derivative_tau
    kdm = K / R * (kpv + K)
    return MotorController((0.0, 0.0, kdm, 0.0, 0.0, p.motor.voltage_limit), CTRL_VEL_FF,
                           kpv, kpv / (kpv + K), K / R)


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
