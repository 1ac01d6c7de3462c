# evvt_mj.sim.guards: the checks after each batch of physics steps (a Simulator mixin).
"""The guards a :class:`~evvt_mj.sim.simulator.Simulator` runs after each batch of physics
steps (:meth:`Guards.check`, called by ``Simulator.step``): a run that went wrong raises
:class:`~evvt_mj.sim.health.SimulationError` instead of returning a normal-looking result,
and every batch is accounted in the run's :class:`~evvt_mj.sim.health.Health`.

A mixin: it reads the simulator's model, data, views and health (set up by
``Simulator.__init__`` and ``reset``), as :class:`evvt_mj.sim.readings.Readings` does.
"""
from __future__ import annotations

import mujoco

from .health import RING_SPEED_TOLERANCE, STOP_BREACH_DEG, SimulationError, mujoco_warnings_since
from ..mjmodel.native import LOSS_MISSING, LOSS_OKCUR, LOSS_TCUR

__all__ = ["MUJOCO_WARNINGS", "Guards"]

#: Every MuJoCo warning: after any of them the state is no longer trusted.
MUJOCO_WARNINGS = tuple((int(getattr(mujoco.mjtWarning, n)), n)
                        for n in sorted(dir(mujoco.mjtWarning)) if n.startswith("mjWARN_"))


class Guards:
    """The guards of :meth:`check` (mixed into :class:`evvt_mj.sim.simulator.Simulator`)."""

    def check(self, t0: float, nstep: int, warnings_before: int | None = None) -> None:
        """The guards after ``nstep`` steps from time ``t0`` [s], and the health account
        (``warnings_before``: :func:`evvt_mj.sim.health.mujoco_warning_count` before the
        steps, to quote MuJoCo's messages).

        SimulationError when MuJoCo has warned (any of :data:`MUJOCO_WARNINGS`; it then
        zeroed the controls or reset the state), when time is not ``t0 + nstep dt``,
        when the phase is more than :data:`evvt_mj.sim.health.STOP_BREACH_DEG` past an end
        stop, or when the ring speed is off its command by more than
        :data:`evvt_mj.sim.health.RING_SPEED_TOLERANCE` (once the ring servo has settled
        after a speed change)."""
        d, dt = self.data, self._dt
        warned = [name for w, name in self._warning_views if w.number]
        t = d.time
        if warned:
            said = mujoco_warnings_since(warnings_before) if warnings_before is not None else []
            raise SimulationError(
                f"MuJoCo warning {', '.join(warned)}", t0, self.state(),
                when=f"in the {nstep} steps from t = {t0:.6g} s", detail=" / ".join(said) + " (the state below is after MuJoCo's "
                "reaction: controls zeroed or mjData reset)" if said else
                "the state below is after MuJoCo's reaction (controls zeroed or mjData reset)")
        if self._loss_at >= 0:
            self._check_losses(t)
        expected = t0 + nstep * dt
        if not abs(t - expected) <= 0.5 * dt:
            raise SimulationError("simulated time did not advance by the steps taken", t,
                                  self.state(), detail=f"expected {expected:.9g} s after "
                                  f"{nstep} steps from {t0:.9g} s (MuJoCo reset the state?)")
        ph, rng = self.phaser_deg(), self.params.gears.phasing_range_deg
        if not -STOP_BREACH_DEG <= ph <= rng + STOP_BREACH_DEG:
            raise SimulationError("the cam phase passed an end stop", t, self.state(),
                                  detail=f"phase {ph:.6g} crank deg, range 0 .. {rng:g} "
                                  f"(+-{STOP_BREACH_DEG:g} allowed)")
        wr_cmd = float(self._ctrl[self.idx.ring_ctrl])
        wd = self.drive_speed()
        ring_err = (wd - wr_cmd) / abs(wr_cmd) if wr_cmd else 0.0
        settled = t >= self._ring_settled_at
        if settled and abs(ring_err) > RING_SPEED_TOLERANCE:
            raise SimulationError("the ring lost its commanded speed", t, self.state(),
                                  detail=f"{'ring' if self.params.belt.rigid else 'crank drive'} "
                                  f"{wd:.6g} rad/s against "
                                  f"{wr_cmd:.6g} (more than {100 * RING_SPEED_TOLERANCE:g} % off)")
        ten, mesh, free = self._ten, 0.0, self._mesh_free
        for j, l0 in self._mesh_pairs:
            v = abs(float(ten[j]) - l0) - free
            if v > mesh:
                mesh = v
        self.health.add(nstep * dt, ph, self.motor_voltage(), self.motor_current(),
                        mesh if self._mesh_pairs else None,
                        ring_err if settled else None)

    def _check_losses(self, t: float) -> None:
        """The mesh losses acted: every step found each mesh's friction row, and the tooth
        forces of the current instant were read (else the losses silently stopped)."""
        ud, b = self._ud, self._loss_at
        if ud[b + LOSS_MISSING]:
            raise SimulationError("a mesh's friction row was missing", t, self.state(),
                                  detail=f"{int(ud[b + LOSS_MISSING])} times the control "
                                  "callback found no frictionloss row of a loss tendon")
        if not (ud[b + LOSS_OKCUR] and ud[b + LOSS_TCUR] == t):
            raise SimulationError("the mesh losses' tooth forces were not read", t, self.state(),
                                  detail=f"newest at t = {ud[b + LOSS_TCUR]:.9g} s "
                                  "(the sensor callback did not run: sensors disabled?)")
