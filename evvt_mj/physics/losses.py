# evvt_mj.physics.losses: the lossy gear set's torques (basic-ratio method).
"""The lossy gear set's quasi-static torques (beyond the paper): Modelica's LossyGear per
mesh, counted in the carrier frame by the basic-ratio method (below).

The basic-ratio method.  Seen from the carrier, the gear set is a fixed-axis train sun ->
planets -> ring of basic ratio rho = (w_s - w_c) / (w_r - w_c) = -nr/ns (Willis, eq. (1));
its two meshes in series transmit eta0 = eta^2 of the power that enters at the driving end
(each mesh eta, Modelica's LossyGear).  At constant speeds (no inertia torques) the
external torques on sun, ring and carrier, Ts, Tr, Tc [N m, positive along the rotation],
balance, Ts + Tr + Tc = 0, and only the sun's and the ring's do work in the carrier frame:
Ps = Ts (w_s - w_c), Pr = Tr (w_r - w_c).  When the sun drives (Ps > 0) the ring's torque
absorbs eta0 of it, -Pr = eta0 Ps, so Tr = -eta0 rho Ts; when the ring drives (Pr > 0),
-Ps = eta0 Pr, so Tr = -rho Ts / eta0.  Hence
    Tr = -eta0^(+1 or -1) rho Ts = eta0^(+-1) (nr/ns) Ts,   Tc = -Ts (1 + eta0^(+-1) nr/ns),
with +1 when the sun drives in the carrier frame.  From Willis, w_s - w_c = nr/(nr + ns)
(w_s - w_r): the carrier-frame sun speed has the sign of the phase rate, so the sun drives
when Ts and the phase rate have the same sign: a cam load (Ts = -Tcam < 0) drives the
train when the phaser retards, and the motor drives it when it advances.  With eta0 = 1:
Tc = -k Ts, the paper's k Tcam of eqs. (13)-(14).
"""

from __future__ import annotations

import math

from ..params.groups import EVVTParams

__all__ = [
    "train_efficiency",
    "sun_drives",
    "lossy_ring_torque",
    "lossy_carrier_torque",
    "mesh_loss_power",
]


def train_efficiency(p: EVVTParams) -> float:
    """eta0 = eta^2 [-]: the carrier-frame efficiency of the sun-planet-ring train (two
    meshes of ``gears.mesh_efficiency`` eta in series)."""
    return p.gears.mesh_efficiency**2


def sun_drives(sun_torque_nm: float, direction: float) -> bool:
    """Whether the sun drives the train in the carrier frame: its external torque
    ``sun_torque_nm`` and the phase rate (of sign ``direction``: > 0 advancing, < 0
    retarding) have the same sign (carrier-frame power Ts (w_s - w_c) > 0)."""
    if direction == 0 or not math.isfinite(direction):
        raise ValueError(f"direction = {direction!r}: must be > 0 (advancing) or < 0 (retarding)")
    return sun_torque_nm * direction > 0


def lossy_ring_torque(p: EVVTParams, sun_torque_nm: float, direction: float) -> float:
    """The ring's external torque Tr = eta0^(+-1) (nr/ns) Ts [N m] that balances the sun's
    external torque ``sun_torque_nm`` (Ts, positive along the rotation; a cam load Tcam of
    eq. (8) is Ts = -Tcam) while the phase moves at a constant rate of sign ``direction``
    (> 0 advancing): exponent +1 when the sun drives in the carrier frame
    (:func:`sun_drives`), -1 when the ring drives (the derivation: the module docstring)."""
    g = p.gears
    e0 = train_efficiency(p)
    f = e0 if sun_drives(sun_torque_nm, direction) else 1.0 / e0
    return f * g.ring_teeth / g.sun_teeth * sun_torque_nm


def lossy_carrier_torque(p: EVVTParams, sun_torque_nm: float, direction: float) -> float:
    """The quasi-static motor (carrier) torque Tc = -(Ts + Tr) = -Ts (1 + eta0^(+-1) nr/ns)
    [N m] that moves the phase at a constant rate of sign ``direction`` (> 0 advancing,
    < 0 retarding) against a constant external torque ``sun_torque_nm`` Ts on the sun
    (positive along the rotation; a cam load Tcam is Ts = -Tcam), inertia and dampers
    left out: Ts + Tr + Tc = 0 with Tr from :func:`lossy_ring_torque`.  Lossless
    (eta = 1) it is the paper's k Tcam (eqs. (13)-(14)); the exponent is +1 when the sun
    drives in the carrier frame (Ts and the phase rate of one sign: retarding under a cam
    load, which then needs less than k Tcam), -1 when the motor drives it (advancing against
    a cam load: more than k Tcam)."""
    return -(sun_torque_nm + lossy_ring_torque(p, sun_torque_nm, direction))


def mesh_loss_power(p: EVVTParams, sun_torque_nm: float, sun_speed_cf: float) -> float:
    """The power [W] the two meshes dissipate in the quasi-static state of
    :func:`lossy_carrier_torque`: (1 - eta0) of the carrier-frame power of the driving
    end, |Ts (w_s - w_c)| when the sun drives, |Tr (w_r - w_c)| = |Ts (w_s - w_c)| / eta0
    when the ring drives.  ``sun_speed_cf`` is the sun's speed relative to the carrier,
    w_s - w_c [rad/s] (the phase rate's sign)."""
    e0 = train_efficiency(p)
    ps = sun_torque_nm * sun_speed_cf
    return (1.0 - e0) * abs(ps) * (1.0 if ps > 0 else 1.0 / e0)
