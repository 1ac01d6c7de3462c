# controllers.feedforward: engine-speed and reference-slope feedforward, eqs. (37)-(38), (55).
"""Feedforward terms of the carrier speed command.

* :class:`RingSpeed`: the ring speed wr (half crank speed), the engine-speed
  feedforward used by every preset (Sec. 7.1, eq. (55)); with it alone the phase holds.
* :class:`ReferenceSlope`: KFF dhref/dt of eq. (37), the derivative filtered as in
  eq. (38).  KFF = 1/6 inverts the gain of eq. (36), Phi = (6/s)(Wc - Wr): a carrier
  running dhref/dt / 6 deg/s faster than the ring moves the phase at dhref/dt.
* :class:`Feedforward`: their sum, the whole of eq. (37).
"""

from __future__ import annotations

from .base import DEFAULT_PERIOD_S, Controller, Sum, check_finite
from .linear import DiscreteTF

__all__ = ["RingSpeed", "ReferenceSlope", "Feedforward", "PAPER_FF_GAIN", "PAPER_FF_TAU_S"]

#: KFF of eq. (37) [deg/s (carrier speed) per crank deg/s of phase] = 1/6 (inverse of eq. (36)).
PAPER_FF_GAIN = 1.0 / 6.0
#: Time constant of the derivative filter s / (0.05 s + 1) of eq. (38) [s].
PAPER_FF_TAU_S = 0.05


class RingSpeed(Controller):
    """Engine-speed feedforward: returns the ring speed (Sec. 7.1, eq. (55)).

    Parameters
    ----------
    period_s : float, optional
        Sample time [s], > 0 (only to match the controllers it is summed with).
    """

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Return ``ring_speed_deg_s`` [deg/s]: the carrier command that holds the phase."""
        return float(ring_speed_deg_s)


class ReferenceSlope(Controller):
    """Reference-slope feedforward gain * dhref/dt of eq. (37), filtered by eq. (38).

    The derivative is s / (tau_s s + 1) sampled by python-control (through
    :class:`DiscreteTF`); its input is the reference only.  ``reset`` settles the
    filter on the current reference, so a held reference gives 0 from the first update.

    Parameters
    ----------
    gain : float, optional
        KFF [deg/s (carrier speed) per crank deg/s of phase], finite; eq. (37): 1/6.
    tau_s : float, optional
        Filter time constant [s], >= 0; eq. (38): 0.05.  0 selects the backward
        difference (see :func:`controllers.filtered_derivative`).
    period_s : float, optional
        Sample time [s], > 0.
    method : str, optional
        Discretisation method (see :func:`controllers.linear.check_method`), Tustin default.

    Attributes
    ----------
    discrete_tf : DiscreteTF
        The sampled filter, output multiplied by ``gain``.
    """

    def __init__(
        self,
        gain: float = PAPER_FF_GAIN,
        tau_s: float = PAPER_FF_TAU_S,
        period_s: float = DEFAULT_PERIOD_S,
        method: str = "tustin",
    ):
        super().__init__(period_s)
        self.gain = check_finite("gain", gain)
        self.discrete_tf = DiscreteTF.from_law(
            ("derivative", tau_s, self.period_s),
            self.period_s,
            method,
            gain=self.gain,
            name="eq. (38)",
        )
        self.tau_s = float(tau_s)
        self.method = self.discrete_tf.method

    def reset(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Filter state as if the reference had been held at ``reference_deg`` for ever."""
        self.discrete_tf.settle(reference_deg)

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Return gain * (filtered dhref/dt) [deg/s]."""
        return self.discrete_tf.step(reference_deg)

    def __repr__(self) -> str:
        return (
            f"ReferenceSlope(gain={self.gain!r}, tau_s={self.tau_s!r}, "
            f"period_s={self.period_s!r}, method={self.method!r})"
        )


class Feedforward(Sum):
    """The feedforward of eq. (37): ReferenceSlope + RingSpeed.

    Parameters
    ----------
    gain, tau_s, period_s, method
        As for :class:`ReferenceSlope`.

    Attributes
    ----------
    slope : ReferenceSlope
    ring : RingSpeed
    """

    def __init__(
        self,
        gain: float = PAPER_FF_GAIN,
        tau_s: float = PAPER_FF_TAU_S,
        period_s: float = DEFAULT_PERIOD_S,
        method: str = "tustin",
    ):
        self.slope = ReferenceSlope(gain=gain, tau_s=tau_s, period_s=period_s, method=method)
        self.ring = RingSpeed(period_s)
        super().__init__(self.slope, self.ring)

    def __repr__(self) -> str:
        s = self.slope
        return (
            f"Feedforward(gain={s.gain!r}, tau_s={s.tau_s!r}, period_s={s.period_s!r}, "
            f"method={s.method!r})"
        )
