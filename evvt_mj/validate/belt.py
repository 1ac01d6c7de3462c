# evvt_mj.validate.belt: the belt drive (beyond the paper).
"""The ring's torsional mode on a compliant belt against :mod:`evvt_mj.physics.belt`."""

from __future__ import annotations

import numpy as np

from ..params.groups import EVVTParams
from ..params.presets import paper
from ..physics import belt
from ..sim.simulator import Simulator
from .rows import Row, _rel

__all__ = ["belt_ringdown", "check_belt_mode"]


# -- beyond the paper: the belt drive's torsional mode ------------------------------------------
def belt_ringdown(p: EVVTParams, torque_nm: float = 1.0, duration=0.1, rpm=1500.0) -> dict:
    """The belt's twist (ring - crank drive [cam rad]) after a step of ``torque_nm`` [N m]
    loading the sun, governor on, cam profile off: its fitted natural frequency, damping
    ratio and level (:func:`evvt_mj.analysis.response.fit_ringdown`) over ``duration`` [s]."""
    from ..analysis.response import fit_ringdown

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


def check_belt_mode(
    stiffnesses=(500.0, 2000.0), damping=0.05, tol_freq=5e-3, tol_zeta=0.05, tol_twist=3e-3
) -> list[Row]:
    """A compliant belt (``belt.stiffness`` > 0, beyond the paper): the ring's torsional
    mode on the belt after a 1 N m load step on the sun, fitted from the model's twist,
    against :func:`evvt_mj.physics.belt.belt_mode` (the eigenvalues of the linear gear set
    from its hand kinematics, with its dampers and the governor (35)), and the twist's level
    against the static (nr/ns) T / k.  Paper preset, 1500 rpm, governor on.

    The frequency's error includes the leapfrog's own (omega dt)^2 / 24, larger on the
    stiffer belt; the twist's includes the governor's transient in the fit's level.  Bars
    (relative): 5e-3 on the frequency, 0.05 on the damping ratio, 3e-3 on the twist."""
    rows = []
    for k in stiffnesses:
        p = paper(belt__stiffness=k, belt__damping=damping)
        mode = belt.belt_mode(p)
        fit = belt_ringdown(p)
        static = belt.static_twist(p, 1.0)
        kk = f"belt {k:g} N m/rad, {damping:g} N m s/rad"
        rows += [
            _rel(
                "belt mode",
                f"natural frequency, {kk}",
                mode["omega_rad_s"],
                fit["omega_rad_s"],
                mode["omega_rad_s"],
                tol_freq,
                "rad/s",
            ),
            _rel(
                "belt mode",
                f"damping ratio, {kk}",
                mode["zeta"],
                fit["zeta"],
                mode["zeta"],
                tol_zeta,
                "-",
            ),
            _rel(
                "belt twist",
                f"static twist under 1 N m on the sun, {kk}",
                static,
                fit["offset"],
                static,
                tol_twist,
                "rad",
            ),
        ]
    return rows
