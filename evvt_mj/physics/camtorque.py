# evvt_mj.physics.camtorque: the cam torque load of Fig. 5 (friction + profile + preload).
"""Cam torque on the sun (camshaft), Fig. 5 of the paper.

Per valve event (lobe) of duration D crank degrees centred at c, with f = (x - c + D/2)/D
in [0, 1) the position across the event:

    T_lobe = A sin(2 pi f) + P (f < 1/2 ? +1 : -1)

- the sinusoid stands for the cam profile working against the valve spring's rise in
  force (resisting while the valve opens, assisting while it closes), and the steps for
  the spring preload (resisting during opening, returned during closing); each lobe
  has zero mean.  A constant friction torque is added once for the camshaft.  Cylinders
  fire 720/N crank degrees apart; each has an intake and an exhaust event.  Angles are
  the camshaft angle in crank degrees, so the events move with the cam phase (an
  advance of phi makes every event happen phi crank degrees earlier).

Default magnitudes (:class:`~evvt_mj.params.CamLoadParams`) are estimates derived
from typical passenger-car valve-train data, not measurements: spring preload about
250 N, lift 10 mm over a 120 cam-deg event, i.e. a mean lever dh/dtheta of about
9.5 mm/rad while opening -> preload step P ~ 2.0-2.4 N m; spring rate about 30 N/mm ->
profile amplitude A ~ 2.5 N m; camshaft bearing and follower friction about 1 N m.
Valve-event timing: intake centre line 110 crank deg after gas-exchange TDC (470 deg
after firing TDC), exhaust 110 deg before it (250 deg), 240 deg durations.

Per physics step the callback (evvt_mj/mjmodel/csrc/camtorque.c) applies the profile's exact mean over
one step's camshaft-angle interval, :func:`cam_torque_mean`: the integral of the
sinusoid in closed form and the preload steps split at their event angles (both in one
antiderivative per lobe, 720-periodic since each lobe has zero mean).  The interval is
centred on the current angle, width sun speed x dt (:func:`step_interval`): MuJoCo's
semi-implicit Euler is the leapfrog scheme, whose kick at the positions of t_k stands for
the impulse over the half steps either side of t_k.  Sampling the point value once per
step instead aliases the steps with rpm and dt; the forward interval (start angle ..
start + sweep) leads by half a step and leaves a first-order error in the mean torque
that the ripple rectifies.  The tests hold the C and Python formulas
(point and mean) against each other.
"""

from __future__ import annotations

import numpy as np

from ..params.groups import CamLoadParams

__all__ = ["lobe_centres_deg", "cam_torque", "cam_torque_mean", "step_interval", "c_arguments"]


def lobe_centres_deg(cam: CamLoadParams) -> np.ndarray:
    """Centre lines [crank deg of camshaft angle, 0..720) of every valve event."""
    out = []
    for i in range(cam.n_cylinders):
        off = 720.0 * i / cam.n_cylinders
        out += [(cam.intake_centre_deg + off) % 720.0] * cam.valves_intake
        out += [(cam.exhaust_centre_deg + off) % 720.0] * cam.valves_exhaust
    return np.array(out, dtype=float)


def cam_torque(cam_angle_deg, cam: CamLoadParams) -> np.ndarray:
    """Cam torque [N m] (a load: it opposes positive sun rotation) at camshaft angles
    given in crank degrees (any shape).  Zero everywhere if ``cam.enabled`` is False."""
    x = np.asarray(cam_angle_deg, dtype=float)
    if not cam.enabled:
        return np.zeros_like(x)
    tq = np.full_like(x, cam.friction_torque)
    d = cam.lobe_duration_deg
    for c in lobe_centres_deg(cam):
        rel = np.mod(x - c + 0.5 * d, 720.0)
        f = rel / d
        inside = rel < d
        tq += np.where(
            inside,
            cam.lobe_amplitude * np.sin(2 * np.pi * f)
            + np.where(f < 0.5, cam.preload_torque, -cam.preload_torque),
            0.0,
        )
    return tq


def _lobe_integral(x, cam: CamLoadParams):
    """Antiderivative [N m crank deg] of one lobe at lobe-local angles x in [0, 720)
    (x = 0 where the event opens); 0 outside the event."""
    d = cam.lobe_duration_deg
    f = x / d
    g = cam.lobe_amplitude * d * (1.0 - np.cos(2 * np.pi * f)) / (
        2 * np.pi
    ) + cam.preload_torque * np.where(f < 0.5, x, d - x)
    return np.where(x < d, g, 0.0)


def cam_torque_mean(cam_angle_deg, sweep_deg, cam: CamLoadParams) -> np.ndarray:
    """Mean cam torque [N m] over the camshaft angles ``cam_angle_deg`` ..
    ``cam_angle_deg + sweep_deg`` [crank deg] (arrays broadcast; sweep of either sign):
    the exact impulse of a physics step divided by the step at constant camshaft speed.
    Where |sweep| < 1e-9 crank deg, the point value :func:`cam_torque`."""
    x = np.asarray(cam_angle_deg, dtype=float)
    s = np.asarray(sweep_deg, dtype=float)
    x, s = np.broadcast_arrays(x, s)
    if not cam.enabled:
        return np.zeros_like(x)
    tiny = np.abs(s) < 1e-9
    safe = np.where(tiny, 1.0, s)
    tot = np.zeros_like(x)
    d = cam.lobe_duration_deg
    for c in lobe_centres_deg(cam):
        x0 = np.mod(x - c + 0.5 * d, 720.0)
        tot += _lobe_integral(np.mod(x0 + s, 720.0), cam) - _lobe_integral(x0, cam)
    return np.where(tiny, cam_torque(x, cam), cam.friction_torque + tot / safe)


def step_interval(cam_angle_deg, sun_speed_rad_s, dt_s):
    """The camshaft-angle interval whose mean torque one physics step applies (the C
    passive callback's choice): centred on ``cam_angle_deg`` [crank deg], width the sun
    speed ``sun_speed_rad_s`` [rad/s] x ``dt_s`` [s] in crank degrees (2 x the camshaft
    angle).  The callback uses the sun's ``qvel``, the speed of the half step before.  Returns (start [crank deg], sweep [crank deg]) for :func:`cam_torque_mean`;
    arrays broadcast."""
    sweep = np.degrees(np.asarray(sun_speed_rad_s, dtype=float)) * 2.0 * dt_s
    return np.asarray(cam_angle_deg, dtype=float) - 0.5 * sweep, sweep


def c_arguments(cam: CamLoadParams, cam_offset_deg: float = 0.0):
    """(cam, lobes) arrays for the C callback: [friction, amplitude, preload, duration,
    offset] and the lobe centres."""
    return (
        np.array(
            [
                cam.friction_torque,
                cam.lobe_amplitude,
                cam.preload_torque,
                cam.lobe_duration_deg,
                cam_offset_deg,
            ]
        ),
        lobe_centres_deg(cam),
    )
