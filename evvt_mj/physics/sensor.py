# evvt_mj.physics.sensor: the cam position sensor (N-slot disc, hall effect, 1/64 deg).
"""Cam position sensor of Sec. 5: a slot of an N-slot disc on the camshaft passes the
hall sensor every 720/N crank degrees of camshaft angle; the engine controller then
knows the crank angle at that instant (from the crank encoder) and so the cam phase,
to the encoder's resolution.  A measurement is therefore an *event in camshaft angle*:

    event j when  crank angle + phase = slot0 + j * 720 / N      [crank deg]

with ``slot0 = initial phase + sensor.offset_deg`` (the run starts at crank angle 0), so
with the phase held the first slot passes ``offset_deg`` crank degrees after the start.
Measured value = true phase at the event + optional Gaussian noise, rounded to
``resolution_deg``.

Where the events are found: for the MuJoCo plant, inside each physics step by the C
control callback (evvt_mj/mjmodel/csrc/sensor.c, linear interpolation of the camshaft angle between
the step's end points); for the analytic plant, by :func:`crossings` below inside each
integration sub-step.  Both use the same rule; the tests hold them together.
The measurement before the first event is the initial phase, quantised (a held
actuator's phase is known when a run starts).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import SensorParams

__all__ = ["CamSensor", "crossings"]


def crossings(cam0: float, cam1: float, slot0: float, pitch: float) -> list[tuple[int, float]]:
    """Slots passed while the camshaft angle goes from ``cam0`` to ``cam1`` [crank deg]
    (forward rotation; ``cam0`` excluded, ``cam1`` included).

    Returns ``[(slot index j, fraction a in (0, 1])]`` with slot0 + j pitch =
    cam0 + a (cam1 - cam0)."""
    if not cam1 > cam0:
        return []
    k0 = math.floor((cam0 - slot0) / pitch)
    k1 = math.floor((cam1 - slot0) / pitch)
    return [(k, (slot0 + k * pitch - cam0) / (cam1 - cam0)) for k in range(k0 + 1, k1 + 1)]


class CamSensor:
    """Turn true-phase slot events into measurements (noise, quantisation).

    Parameters
    ----------
    params : SensorParams
        Slots, resolution [crank deg], alignment offset [crank deg], noise standard
        deviation [crank deg] and seed.
    """

    def __init__(self, params: SensorParams):
        self.params = params
        self.reset(0.0)

    @property
    def pitch_deg(self) -> float:
        """Camshaft angle between slots [crank deg] = 720 / slots."""
        return self.params.pitch_deg

    def reset(self, initial_phase_deg: float) -> float:
        """Start a run: reseed the noise and return the initial measurement [crank deg]."""
        self._rng = None  # the noise generator, seeded at the first noisy measurement
        self.slot0_deg = float(initial_phase_deg) + self.params.offset_deg
        return self.quantise(float(initial_phase_deg))

    def quantise(self, phase_deg: float) -> float:
        """Round to the resolution [crank deg] (no-op when it is 0)."""
        q = self.params.resolution_deg
        return float(phase_deg) if q == 0 else float(np.round(phase_deg / q) * q)

    def measure(self, phase_deg: float) -> float:
        """Measurement [crank deg] of a true phase at an event: noise, then rounding."""
        x = float(phase_deg)
        if self.params.noise_deg > 0:
            if self._rng is None:
                self._rng = np.random.default_rng(self.params.seed)
            x += float(self._rng.normal(0.0, self.params.noise_deg))
        return self.quantise(x)
