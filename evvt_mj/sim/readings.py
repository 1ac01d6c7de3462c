# evvt_mj.sim.readings: what a simulator's state reads as, in the paper's units.
"""The named accessors of :class:`evvt_mj.sim.simulator.Simulator` (a mixin).

They only read the current ``mjData`` (sensor data, speeds, controls, constraint forces)
and convert it to the public units: phase and crank angle in crank degrees, speeds in
rad/s, voltage in V, current in A, tooth forces in N.  The attributes they read
(``data``, ``params``, ``idx``, the numpy views ``_sd``, ``_qv``, ``_qa``, ``_ctrl``, the
sensor addresses ``_a_*`` and ``_tooth_adr``, ``_dt``, ``_vmax``, ``_ctl``, ``_rpm``) are set by
``Simulator.__init__`` and ``reset``; stepping, inputs and guards stay in
:mod:`evvt_mj.sim.simulator`.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

__all__ = ["Readings"]


class Readings:
    """State -> named quantities (mixed into :class:`~evvt_mj.sim.simulator.Simulator`)."""

    def state(self) -> dict:
        """The state in a few numbers (for error messages): phase [crank deg], ring,
        carrier and sun speeds [rad/s], motor voltage [V] and current [A]."""
        return {"phase_deg": self.phase_deg(), "ring_rad_s": self.ring_speed(),
                "carrier_rad_s": self.carrier_speed(), "sun_rad_s": self.sun_speed(),
                "motor_v": self.motor_voltage(), "motor_a": self.motor_current()}

    def cam_angle_deg(self) -> float:
        """Camshaft angle [crank deg] = crank angle + cam phase: the angle the sensor
        slots and the cam lobes are placed in."""
        return self.crank_angle_deg() + self.phase_deg()

    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    def _s(self, name):
        return float(self._sd[self._sens[name]])

    def phase_deg(self) -> float:
        """Cam phase [crank deg]: 2 x (sun - ring) angle (eq. (3)), 0 at the retard stop;
        with a belt drive (``belt.stiffness`` > 0) the camshaft against the crank,
        2 x (sun - crank drive), what the cam sensor measures: the phaser's own angle
        (:meth:`phaser_deg`) plus twice the belt's twist."""
        return math.degrees(float(self._sd[self._a_phase])) * 2.0

    def phaser_deg(self) -> float:
        """The phaser's angle [crank deg], 2 x (sun - ring), between its end stops (0 and
        ``gears.phasing_range_deg``); :meth:`phase_deg` with a rigid drive."""
        return math.degrees(float(self._sd[self._a_stops])) * 2.0

    def play_deg(self) -> float:
        """The sun's offset from its rigid-mesh angle [crank deg of phase]: 2 sigma,
        sigma = (sun - ring) - k (carrier - ring) [cam rad] = (x_sp - x_pr) / rs, the
        meshes' coordinates (:mod:`evvt_mj.physics.meshes`).  In the play it lies within
        +-(360/pi) b / rs (the play 2 b / rs in all, :func:`evvt_mj.physics.meshes.backlash_play`);
        0 up to the rigid meshes' compliance."""
        q, i = self.data.qpos, self.idx
        ring = q[i.ring_qpos]
        sigma = (q[i.sun_qpos] - ring) - self.params.gears.k * (q[i.carrier_qpos] - ring)
        return math.degrees(float(sigma)) * 2.0

    def crank_angle_deg(self) -> float:
        """Crank angle [crank deg] = 2 x the drive's angle (the ring, or behind a belt
        the crank drive, turns at half crank speed)."""
        return math.degrees(float(self._sd[self._a_ring_angle])) * 2.0

    def drive_speed(self) -> float:
        """Speed of the crank drive [rad/s], half the crank speed, at the current
        instant: the ring's with a rigid drive, else the crank body's behind the belt
        (what an engine controller knows from its crank sensor)."""
        return self.speed_now(self.idx.drive_dof)

    def drive_speed_deg_s(self) -> float:
        """:meth:`drive_speed` [deg/s], the unit of the carrier speed command."""
        return math.degrees(self.drive_speed())

    def speed_now(self, dof: int) -> float:
        """Speed [rad/s] of degree of freedom ``dof`` at the current instant.

        MuJoCo's ``qvel`` after a step is that step's mean speed (semi-implicit Euler is
        the leapfrog scheme: velocities at the half steps); the speed at the step's
        instant is v_k + (dt/2) a_k, with a_k the acceleration of the current state (the
        ``qacc`` of the last mj_forward, which every :meth:`step` ends with)."""
        return float(self._qv[dof]) + 0.5 * self._dt * float(self._qa[dof])

    def ring_speed(self) -> float:
        """Ring speed [rad/s] at the current instant (:meth:`speed_now`)."""
        return self.speed_now(self.idx.ring_dof)

    def carrier_speed(self) -> float:
        """Carrier (motor shaft) speed [rad/s] at the current instant (:meth:`speed_now`)."""
        return self.speed_now(self.idx.carrier_dof)

    def sun_speed(self) -> float:
        """Sun (camshaft) speed [rad/s] at the current instant (:meth:`speed_now`)."""
        return self.speed_now(self.idx.sun_dof)

    def ring_speed_deg_s(self) -> float:
        """Ring speed [deg/s], the unit of the carrier speed command."""
        return math.degrees(self.ring_speed())

    def engine_rpm(self) -> float:
        """Commanded engine speed [rpm]."""
        return self._rpm

    def motor_current(self) -> float:
        """Motor current [A] = motor torque / K."""
        return float(self._sd[self._a_torque]) / self.params.motor.torque_constant

    def motor_voltage(self) -> float:
        """Motor terminal voltage [V] applied at the current state: the dcmotor's drive
        voltage (R/K) tau_c + K w clamped to the limit (governor on), or the commanded
        voltage clamped (governor off)."""
        p, ctrl = self.params, self._ctrl
        K, R, vmax = p.motor.torque_constant, p.motor.resistance, self._vmax
        c = float(ctrl[self.idx.motor_ctrl])
        if not p.governor.enabled:
            return min(max(c, -vmax), vmax)
        w = self.carrier_speed()
        kdm = self._ctl.controller[2]      # the dcmotor's own velocity gain (0: ff holds it)
        tau_c = kdm * (c - w) + float(ctrl[self.idx.motor_ctrl + 1])
        return min(max(R / K * tau_c + K * w, -vmax), vmax)

    def tooth_forces(self) -> np.ndarray:
        """Tangential tooth forces [N] of every mesh, shape (n_planets, 2):
        (sun-planet, planet-ring), each the force along its mesh tendon (pitch-arc
        length relative to the carrier; positive lengthens it).  Rigid meshes: the
        equality's constraint force; meshes with play: the limit constraint's, 0 inside
        the play; elastic meshes: the spring and damper, -k dz(x) - c dx/dt (dz the
        distance beyond the play).  The normal tooth force of eqs. (8)-(11) is this /
        cos(pressure angle).  With mesh losses (``gears.mesh_efficiency`` < 1) it is the
        force the driving member puts through the teeth, the model's ``tooth_force_*``
        sensors (evvt_mj/mjmodel/csrc/losses.c ``evvt_mesh_loss()``)."""
        if self._tooth_adr is not None:
            return self._sd[self._tooth_adr].astype(float)
        d, g = self.data, self.params.gears
        kind = g.mesh_kind
        tendons = self.idx.mesh_tendon
        out = np.zeros((len(tendons), 2))
        if kind == "elastic":
            half = 0.5 * g.backlash
            for i, pair in enumerate(tendons):
                for j, t in enumerate(pair):
                    x = float(d.ten_length[t])
                    dz = x - half if x > half else (x + half if x < -half else 0.0)
                    out[i, j] = -g.mesh_stiffness * dz - g.mesh_damping * float(d.ten_velocity[t])
            return out
        C = mujoco.mjtConstraint
        if kind == "rigid":
            ids = {int(d.efc_id[i]): float(d.efc_force[i]) for i in range(d.nefc)
                   if d.efc_type[i] == C.mjCNSTR_EQUALITY}
            for i, (a, b) in enumerate(self.idx.mesh_eq):
                out[i] = ids.get(a, 0.0), ids.get(b, 0.0)
            return out
        # play: a limit row's Jacobian is the tendon's at the lower end, its negative at
        # the upper; its force (>= 0) pushes the tendon back inside the play
        ten = {}
        for i in range(d.nefc):
            if d.efc_type[i] == C.mjCNSTR_LIMIT_TENDON:
                t = int(d.efc_id[i])
                sign = -1.0 if float(d.ten_length[t]) > 0.0 else 1.0
                ten[t] = ten.get(t, 0.0) + sign * float(d.efc_force[i])
        for i, (a, b) in enumerate(tendons):
            out[i] = ten.get(a, 0.0), ten.get(b, 0.0)
        return out
