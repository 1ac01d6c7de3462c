# evvt_mj.render.viewer: the closed loop live in MuJoCo's interactive viewer.
"""``evvt view``: a controller running the EVVT model in real time in
``mujoco.viewer.launch_passive``.

:class:`ControlLoop` is the loop of :func:`evvt_mj.sim.closedloop.run_closed_loop` one
control period at a time on the MuJoCo model (:class:`evvt_mj.sim.simulator.Simulator`,
cam load included): at every instant t = k T the new sensor slot events are measured,
the controller gets the reference at the current crank angle and the latest
measurement, and its command is held while the physics advances to (k + 1) T.
:func:`run_viewer` steps it under a viewer handle, syncing after each period and
sleeping so that simulated time keeps pace with the wall clock (``slowmo`` times
slower).  Nothing here needs a display except :func:`view`, which checks for one
first.
"""

from __future__ import annotations

import math
import os
import time

__all__ = ["ControlLoop", "run_viewer", "view", "display_available", "NO_DISPLAY"]

#: The headless message of ``evvt view`` (exit status 1).
NO_DISPLAY = (
    "evvt view: no display (DISPLAY/WAYLAND_DISPLAY unset); render offline with: "
    "evvt animate --out run.mp4 ..."
)


def display_available(environ=None) -> bool:
    """True if ``DISPLAY`` or ``WAYLAND_DISPLAY`` is set (in ``environ``, default os.environ)."""
    env = os.environ if environ is None else environ
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


class ControlLoop:
    """A controller closing the loop around the MuJoCo model, one period per :meth:`step`.

    Parameters
    ----------
    controller : controllers.Controller
        ``period_s`` [s], ``reset(...)`` and ``update(reference_deg, measured_deg,
        ring_speed_deg_s) -> carrier speed command [deg/s]``.
    reference : evvt_mj.sim.references.Reference
        Phase reference [crank deg] as a function of crank angle.
    params : EVVTParams
        Model parameters (sensor, cam load, oil ...).
    rpm : float
        Engine speed [rpm].
    teeth : bool
        Build the visual teeth (no effect on the physics; the viewer wants them).
    initial_phase_deg : float, optional
        Held phase at the start [crank deg]; default the reference's initial value.

    Attributes
    ----------
    sim : Simulator
        ``sim.model`` and ``sim.data`` are what a viewer shows.
    time, phase_deg, reference_deg, measured_deg, command_deg_s : float
        State after the last :meth:`step` [s, crank deg, deg/s].
    """

    def __init__(
        self,
        controller,
        reference,
        params,
        rpm: float = 1500.0,
        teeth: bool = True,
        initial_phase_deg: float | None = None,
    ):
        from ..physics.sensor import CamSensor
        from ..sim.plants import MujocoPlant

        period = float(getattr(controller, "period_s", 0.0) or 0.0)
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"controller.period_s = {period!r}: must be a finite number > 0")
        if not 0.0 < rpm <= 20000:
            raise ValueError(f"rpm = {rpm!r}: must be in (0, 20000]")
        self.controller, self.reference, self.params = controller, reference, params
        self.rpm = float(rpm)
        self.period_s = period
        self.plant = MujocoPlant(params, teeth=teeth)
        self.sim = self.plant.sim
        self.sensor = CamSensor(params.sensor)
        self.initial_phase_deg = (
            float(reference(0.0, rpm)) if initial_phase_deg is None else float(initial_phase_deg)
        )
        self.reset()

    def reset(self) -> None:
        """Back to the held start (time 0, the initial phase, the controller reset)."""
        self.plant.reset(self.initial_phase_deg, self.rpm)
        self.k = 0
        self.measured_deg = self.sensor.reset(self.initial_phase_deg)
        self.reference_deg = float(self.reference(self.sim.crank_angle_deg(), self.rpm))
        self.command_deg_s = math.nan
        self.controller.reset(self.reference_deg, self.measured_deg, self.sim.ring_speed_deg_s())

    @property
    def time(self) -> float:
        """Simulated time [s] (whole physics steps since the reset)."""
        return self.plant.time

    def phase_deg(self) -> float:
        """Cam phase [crank deg]."""
        return self.sim.phase_deg()

    def running(self):
        """Context keeping the simulator's callbacks installed over many steps."""
        return self.sim.installed()

    def step(self) -> None:
        """One control period: measure, command, advance to the next control instant."""
        from ..sim.closedloop import control_instant

        with self.plant.running():
            self.measured_deg, self.reference_deg, self.command_deg_s = control_instant(
                self.controller,
                self.reference,
                self.plant,
                self.sensor,
                self.measured_deg,
                self.rpm,
            )
            self.k += 1
            self.plant.advance_to(self.k * self.period_s)  # guarded by the simulator

    def status(self) -> str:
        """One line: time, reference, phase, measurement and command."""
        return (
            f"t {self.time:7.3f} s  reference {self.reference_deg:6.2f}  phase "
            f"{self.phase_deg():6.2f}  measured {self.measured_deg:6.2f} crank deg  "
            f"command {self.command_deg_s:8.1f} deg/s"
        )


def run_viewer(
    loop: ControlLoop,
    viewer,
    *,
    slowmo: float = 1.0,
    duration_s: float | None = None,
    clock=time.monotonic,
    sleep=time.sleep,
) -> int:
    """Step ``loop`` under ``viewer`` in real time until the window closes.

    Parameters
    ----------
    loop : ControlLoop
    viewer : mujoco.viewer.Handle
        Anything with ``is_running()``, ``sync()`` and ``lock()``; ``set_texts`` is used
        for an overlay if present.
    slowmo : float
        Simulated time runs ``slowmo`` times slower than the wall clock [-].
    duration_s : float, optional
        Stop after this much simulated time [s]; default: when the window closes.
    clock, sleep
        Wall clock [s] and sleep (for tests).

    Returns
    -------
    int
        Control periods stepped.
    """
    if not (math.isfinite(slowmo) and slowmo > 0):
        raise ValueError(f"slowmo = {slowmo!r}: must be a finite number > 0")
    texts = getattr(viewer, "set_texts", None)
    periods = 0
    t_wall0, t_sim0 = clock(), loop.time
    with loop.running():
        loop.sim.forward()  # launch_passive ran mj_forward without the C callbacks
        while viewer.is_running():
            if duration_s is not None and loop.time >= duration_s - 1e-12:
                break
            with viewer.lock():
                loop.step()
            periods += 1
            if texts is not None:
                texts((None, None, "evvt view", loop.status()))
            viewer.sync()
            ahead = t_wall0 + (loop.time - t_sim0) * slowmo - clock()
            if ahead > 0:
                sleep(ahead)
            elif ahead < -0.25:  # fell behind (slow machine): do not race
                t_wall0, t_sim0 = clock(), loop.time
    return periods


def view(
    loop_factory, *, slowmo: float = 1.0, duration_s: float | None = None, environ=None, out=None
) -> int:
    """Open the passive viewer on ``loop_factory()`` and run it; 1 without a display.

    ``loop_factory`` builds the :class:`ControlLoop` (called only when a display is
    available, so a headless call costs nothing).  Returns the exit status.
    """
    import sys

    if not display_available(environ):
        print(NO_DISPLAY, file=sys.stderr if out is None else out)
        return 1
    import mujoco.viewer

    loop = loop_factory()
    with mujoco.viewer.launch_passive(loop.sim.model, loop.sim.data) as v:
        run_viewer(loop, v, slowmo=slowmo, duration_s=duration_s)
    return 0
