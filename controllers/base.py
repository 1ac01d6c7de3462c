# controllers.base: the Controller interface, the error convention and composition by sum.
"""The abstract :class:`Controller`, the error convention and :class:`Sum`.

A controller is called every ``period_s`` seconds with the phase reference, the latest
cam-phase measurement (both crank degrees) and the ring-gear speed (deg/s) and returns
its contribution to the carrier speed command (deg/s).  Contributions add: ``a + b``
is a :class:`Sum` whose command is the sum of its parts' commands.

Only a controller that contains the ring speed (:class:`controllers.RingSpeed`, the
engine-speed feedforward of eq. (55)) returns a *total* carrier speed command;
feedback parts (PD, OCC, ...) return a *deviation* from the ring speed, which is what
the plant (40) sees as its input (the phase moves with the carrier-ring difference, eq. (36)).
"""

from __future__ import annotations

import abc
import math
import numbers

__all__ = ["Controller", "Sum", "error", "DEFAULT_PERIOD_S"]

#: Default control period [s] (Sec. 4: control output every 5 ms).
DEFAULT_PERIOD_S = 5e-3


def error(reference, measured):
    """Phase error of the whole package, e = reference - measured.

    Parameters
    ----------
    reference, measured : float
        Phase reference and measured cam phase [crank deg].

    Returns
    -------
    float
        e [crank deg].  Positive error -> command a faster carrier -> the phase
        advances (eq. (36): Phi = (6/s)(Wc - Wr)), so every feedback gain is positive.
    """
    return reference - measured


def _is_number(value) -> bool:
    if type(value) is float:  # the common case, without the abstract class's check
        return True
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def check_finite(name: str, value) -> float:
    """Return ``float(value)`` or raise ``ValueError("name = value: rule")``."""
    if not _is_number(value) or not math.isfinite(float(value)):
        raise ValueError(f"{name} = {value!r}: must be a finite number")
    return float(value)


def check_positive(name: str, value) -> float:
    """Return ``float(value)`` if finite and > 0, else raise ValueError."""
    if not _is_number(value) or not math.isfinite(float(value)) or float(value) <= 0:
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")
    return float(value)


def check_nonneg(name: str, value) -> float:
    """Return ``float(value)`` if finite and >= 0, else raise ValueError."""
    if not _is_number(value) or not math.isfinite(float(value)) or float(value) < 0:
        raise ValueError(f"{name} = {value!r}: must be a finite number >= 0")
    return float(value)


class Controller(abc.ABC):
    """Abstract cam-phase controller with a fixed sample time.

    Subclasses implement :meth:`update`; stateful ones also :meth:`reset`.  A subclass
    that defines no ``__init__`` gets the default period; one that does should call
    ``super().__init__(period_s)``.

    Parameters
    ----------
    period_s : float, optional
        Sample time [s], > 0.  Fixed at construction (a discretised controller is
        only valid at the period it was sampled with).
    """

    _period_s: float = DEFAULT_PERIOD_S

    def __init__(self, period_s: float = DEFAULT_PERIOD_S):
        self._period_s = check_positive("period_s", period_s)

    @property
    def period_s(self) -> float:
        """Sample time [s]; :meth:`update` must be called every ``period_s`` seconds."""
        return self._period_s

    def reset(self, reference_deg: float, measured_deg: float, ring_speed_deg_s: float) -> None:  # noqa: B027
        """Put the internal states in steady state before the first :meth:`update`.

        Steady state means: filters as if their inputs had been constant for ever at
        these values (so a held error gives a constant command from the first update),
        derivatives with no kick on the first update.  Controllers with an integrator
        have no such state for a non-zero error and start from zero (see
        :class:`controllers.DiscreteTF`).  The default does nothing (stateless).

        Parameters
        ----------
        reference_deg : float
            Phase reference at the first update [crank deg].
        measured_deg : float
            Measured cam phase at the first update [crank deg].
        ring_speed_deg_s : float
            Ring-gear speed [deg/s].
        """

    @abc.abstractmethod
    def update(self, reference_deg: float, measured_deg: float, ring_speed_deg_s: float) -> float:
        """Advance one period and return this controller's command contribution.

        Parameters
        ----------
        reference_deg : float
            Phase reference at this instant [crank deg].
        measured_deg : float
            Latest cam-phase measurement [crank deg] (may be held between sensor updates).
        ring_speed_deg_s : float
            Ring-gear speed [deg/s] (half crank speed).

        Returns
        -------
        float
            Contribution to the carrier speed command [deg/s]; the total command only
            if the controller includes the ring speed.
        """

    def __add__(self, other):
        if not isinstance(other, Controller):
            return NotImplemented
        return Sum(self, other)

    def __radd__(self, other):
        # 0 + controller, so that the builtin sum() works.
        if isinstance(other, (int, float)) and not isinstance(other, bool) and other == 0:
            return self
        return NotImplemented

    def __repr__(self) -> str:
        return f"{type(self).__name__}(period_s={self.period_s!r})"


class Sum(Controller):
    """Sum of controllers: the commands of the parts add.

    Parts are shared, not copied; nested plain sums are flattened.

    Parameters
    ----------
    *parts : Controller
        At least one controller; all with the same ``period_s`` [s].
    """

    def __init__(self, *parts: Controller):
        if not parts:
            raise ValueError("parts = (): a Sum needs at least one Controller")
        flat: list[Controller] = []
        for i, p in enumerate(parts):
            if not isinstance(p, Controller):
                raise ValueError(f"parts[{i}] = {p!r}: must be a Controller")
            flat.extend(p.parts if type(p) is Sum else (p,))
        period = flat[0].period_s
        for i, p in enumerate(flat):
            if not math.isclose(p.period_s, period, rel_tol=1e-9, abs_tol=0.0):
                raise ValueError(
                    f"parts[{i}].period_s = {p.period_s!r}: must equal parts[0].period_s = {period!r}"
                )
        super().__init__(period)
        self.parts: tuple[Controller, ...] = tuple(flat)

    def reset(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Reset every part (see :meth:`Controller.reset`)."""
        for p in self.parts:
            p.reset(reference_deg, measured_deg, ring_speed_deg_s)

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Update every part and return the sum of their commands [deg/s]."""
        total = 0
        for p in self.parts:
            total += p.update(reference_deg, measured_deg, ring_speed_deg_s)
        return float(total)

    def __repr__(self) -> str:
        return " + ".join(repr(p) for p in self.parts)
