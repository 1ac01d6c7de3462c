# evvt_mj.sim.references: cam-phase references in crank angle and engine cycles.
"""Phase references for the closed loop, defined in crank angle so that they hold at any
engine speed.

A reference is a callable ``ref(crank_deg, rpm) -> phase [crank deg]``: ``crank_deg`` is
the crank angle since the start of the run (crank degrees; one engine cycle = 720), and
``rpm`` the engine speed, used only by references given in hertz (time = crank / (6 rpm)).
Every reference starts at ``start_cycle`` engine cycles after the run's start (a settled
hold before it), and ``cycle_ends(n)`` gives the crank angles at the end of each engine
cycle after that start: where the paper reads its errors (Tables 2-3).

Shapes:

* :func:`transition` - Sec. 4: a 40 crank-deg retard in three engine cycles, constant
  slope within each cycle (1/2, 1/3 and 1/6 of the change), then held.
* :func:`bench_transition` - Sec. 7.3: a 20 crank-deg advance (or retard) in three
  cycles, 10, 6.67 and 3.33 deg.
* :class:`Step`, :class:`Square`, :class:`Sine` - steps, square waves and sinusoids
  (Sec. 7.3, Figs. 11 and 13), periods in engine cycles or frequencies in Hz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params.fields import check_number

__all__ = [
    "Reference",
    "Ramps",
    "Step",
    "Square",
    "Sine",
    "Samples",
    "transition",
    "bench_transition",
    "CYCLE_DEG",
    "cycle_seconds",
    "crank_rate_deg_s",
]

CYCLE_DEG = 720.0  # one four-stroke engine cycle [crank deg]
START_TOL_DEG = 1e-6  # a reference starts this far after its start angle [crank deg]


def crank_rate_deg_s(rpm: float) -> float:
    """Crank speed [crank deg/s] at ``rpm`` [rpm] = 6 rpm."""
    return 6.0 * float(rpm)


def cycle_seconds(rpm: float) -> float:
    """Duration of one engine cycle [s] at ``rpm`` (80 ms at 1500 rpm)."""
    return CYCLE_DEG / crank_rate_deg_s(rpm)


def _finite(name, v):
    return check_number(name, v)


def _positive(name, v):
    return check_number(name, v, positive=True)


@dataclass(frozen=True)
class Reference:
    """Base: ``initial_deg`` held until ``start_cycle`` engine cycles after the start."""

    initial_deg: float = 20.0
    start_cycle: float = 1.0

    def __post_init__(self):
        _finite("reference.initial_deg", self.initial_deg)
        if _finite("reference.start_cycle", self.start_cycle) < 0:
            raise ValueError(f"reference.start_cycle = {self.start_cycle!r}: must be >= 0")
        # the start [crank deg], for the scalar path of __call__
        object.__setattr__(self, "_start_deg", self.start_cycle * CYCLE_DEG)

    @property
    def start_crank_deg(self) -> float:
        """Crank angle [crank deg since the run's start] at which the reference starts."""
        return self.start_cycle * CYCLE_DEG

    def __call__(self, crank_deg, rpm: float = 1500.0):
        """Phase reference [crank deg] at crank angles ``crank_deg`` [crank deg since
        the start of the run] (scalar or array) and engine speed ``rpm``."""
        if type(crank_deg) is float and self._shape_scalar is not None:
            # one control instant: the same arithmetic on a Python float, without
            # numpy's per-call cost (tests hold the two equal bit for bit)
            x = crank_deg - self._start_deg
            x = x if x > START_TOL_DEG else 0.0
            return float(self.initial_deg + (self._shape_scalar(x, rpm) if x > 0 else 0.0))
        x = np.asarray(crank_deg, dtype=float) - self.start_crank_deg
        # the start is taken as reached only START_TOL_DEG after it: a plant's crank
        # angle carries round-off (MuJoCo's ring angle ~1e-10 deg), and a step that
        # starts on a control instant must not fall on either side by chance
        x = np.where(x > START_TOL_DEG, x, 0.0)
        out = self.initial_deg + np.where(x > 0, self._shape(x, rpm), 0.0)
        return float(out) if out.ndim == 0 else out

    def _shape(self, x, rpm):  # change from initial_deg, x >= 0 crank deg
        return np.zeros_like(x)

    #: ``_shape`` of one float x > 0 in plain floating point, the same operations in the
    #: same order (None: the subclass has none, numpy evaluates it)
    _shape_scalar = None

    def cycle_ends(self, n: int) -> np.ndarray:
        """Crank angles [crank deg since the run's start] of the ends of the first ``n``
        engine cycles after the reference starts."""
        return self.start_crank_deg + CYCLE_DEG * np.arange(1, int(n) + 1)

    def at_time(self, t_s, rpm: float):
        """The reference at times ``t_s`` [s] at a constant ``rpm``."""
        return self(np.asarray(t_s, dtype=float) * crank_rate_deg_s(rpm), rpm)

    def describe(self) -> dict:
        """Name and fields, for reports."""
        from dataclasses import asdict

        return {"type": type(self).__name__, **asdict(self)}


@dataclass(frozen=True)
class Ramps(Reference):
    """Piecewise-linear change of ``change_deg`` spread over consecutive engine cycles:
    ``fractions[i]`` of the change in cycle i (constant slope within a cycle), then held.
    """

    change_deg: float = -40.0
    fractions: tuple = (1 / 2, 1 / 3, 1 / 6)

    def __post_init__(self):
        super().__post_init__()
        _finite("reference.change_deg", self.change_deg)
        fr = tuple(float(f) for f in self.fractions)
        if not fr or any(not math.isfinite(f) for f in fr) or abs(sum(fr) - 1.0) > 1e-9:
            raise ValueError(
                f"reference.fractions = {self.fractions!r}: must be finite and sum to 1"
            )
        object.__setattr__(self, "fractions", fr)
        # the scalar shape's (_shape_scalar) factors: each cycle's change, as _shape's
        # change_deg * fractions[i], and the sums of the whole changes before each cycle
        steps = tuple(self.change_deg * f for f in fr)
        whole = [0.0]
        for step in steps:
            whole.append(whole[-1] + step * 1.0)
        object.__setattr__(self, "_steps", steps)
        object.__setattr__(self, "_whole", tuple(whole))

    def _shape(self, x, rpm):
        out = np.zeros_like(x)
        for i, f in enumerate(self.fractions):
            out += self.change_deg * f * np.clip(x / CYCLE_DEG - i, 0.0, 1.0)
        return out

    def _shape_scalar(self, x, rpm):
        # _shape's sum in cycle i (x > 0): the whole changes of the cycles before (each
        # times 1.0, exact) added in order, then this cycle's part; the later ones times
        # 0.0 change no sum that starts at +0.0, and are left out; after the last cycle,
        # every whole change
        cycles = x / CYCLE_DEG
        i = int(cycles)
        if i >= len(self._steps):
            return self._whole[-1]
        return self._whole[i] + self._steps[i] * (cycles - i)

    @property
    def final_deg(self) -> float:
        return self.initial_deg + self.change_deg


def transition(
    initial_deg: float = 42.5, change_deg: float = -40.0, start_cycle: float = 1.0
) -> Ramps:
    """Sec. 4's SI/HCCI transition reference: a ``change_deg`` = -40 crank-deg retard
    completed in three engine cycles, 1/2, 1/3 and 1/6 of it in cycles 1, 2 and 3
    (20, 13.33 and 6.67 deg), then held.  The default starts 2.5 deg below the
    45-deg advance stop and ends 2.5 deg above the retard stop."""
    return Ramps(initial_deg=initial_deg, start_cycle=start_cycle, change_deg=change_deg)


def bench_transition(
    initial_deg: float = 5.0, change_deg: float = 20.0, start_cycle: float = 1.0
) -> Ramps:
    """Sec. 7.3's trajectory: a 20 crank-deg advance (negative ``change_deg``: retard)
    in three engine cycles, 10, 6.67 and 3.33 deg."""
    return Ramps(initial_deg=initial_deg, start_cycle=start_cycle, change_deg=change_deg)


@dataclass(frozen=True)
class Step(Reference):
    """A step of ``amplitude_deg`` at the start."""

    amplitude_deg: float = 20.0

    def __post_init__(self):
        super().__post_init__()
        _finite("reference.amplitude_deg", self.amplitude_deg)

    def _shape(self, x, rpm):
        return np.full_like(x, self.amplitude_deg)

    def _shape_scalar(self, x, rpm):
        return self.amplitude_deg


def _period_crank(self, rpm):
    """Period [crank deg] from period_cycles or frequency_hz."""
    if self.frequency_hz is not None:
        return crank_rate_deg_s(rpm) / self.frequency_hz
    return self.period_cycles * CYCLE_DEG


def _check_period(self):
    if (self.period_cycles is None) == (self.frequency_hz is None):
        raise ValueError(
            f"reference.period_cycles = {self.period_cycles!r}, frequency_hz = "
            f"{self.frequency_hz!r}: give exactly one"
        )
    if self.period_cycles is not None:
        _positive("reference.period_cycles", self.period_cycles)
    else:
        _positive("reference.frequency_hz", self.frequency_hz)
    _finite("reference.amplitude_deg", self.amplitude_deg)


@dataclass(frozen=True)
class Square(Reference):
    """Square wave about ``initial_deg``: +amplitude for the first half period, then
    -amplitude, repeating; period in engine cycles or frequency in Hz (one of them)."""

    amplitude_deg: float = 10.0
    period_cycles: float | None = 25.0
    frequency_hz: float | None = None

    def __post_init__(self):
        super().__post_init__()
        _check_period(self)

    def _shape(self, x, rpm):
        ph = np.mod(x / _period_crank(self, rpm), 1.0)
        return np.where(ph < 0.5, self.amplitude_deg, -self.amplitude_deg)


@dataclass(frozen=True)
class Sine(Reference):
    """Sinusoid ``initial_deg + amplitude sin(2 pi x / period)`` from the start; period
    in engine cycles or frequency in Hz (one of them).  Sec. 7.3: 10 deg about 20 deg,
    0.01-2 Hz."""

    amplitude_deg: float = 10.0
    period_cycles: float | None = None
    frequency_hz: float | None = 1.0

    def __post_init__(self):
        super().__post_init__()
        _check_period(self)

    def _shape(self, x, rpm):
        return self.amplitude_deg * np.sin(2 * np.pi * x / _period_crank(self, rpm))


@dataclass(frozen=True, eq=False)
class Samples(Reference):
    """A sampled sequence: ``initial_deg + values[k]`` over [k, k + 1) ``sample_s`` after
    the start, then ``initial_deg`` again (e.g. the inverse PRBS of Table 5).

    ``values`` [crank deg] are deviations from ``initial_deg``; ``sample_s`` [s] is in
    time, so the sequence is the same at any engine speed.
    """

    values: tuple = ()
    sample_s: float = 0.005
    name: str = "samples"

    def __post_init__(self):
        super().__post_init__()
        v = np.asarray(self.values, dtype=float).reshape(-1)
        if v.size == 0 or not np.all(np.isfinite(v)):
            raise ValueError(
                f"reference.values: must be a non-empty sequence of finite numbers "
                f"(got {v.size} values)"
            )
        object.__setattr__(self, "values", tuple(v.tolist()))
        object.__setattr__(self, "_v", np.append(v, 0.0))
        _positive("reference.sample_s", self.sample_s)

    @property
    def duration_s(self) -> float:
        """Length of the sequence [s]."""
        return len(self.values) * self.sample_s

    def _shape(self, x, rpm):
        k = np.floor(x / crank_rate_deg_s(rpm) / self.sample_s + 1e-9).astype(int)
        return self._v[np.clip(k, 0, len(self.values))]

    def describe(self) -> dict:
        v = np.asarray(self.values)
        return {
            "type": "Samples",
            "name": self.name,
            "initial_deg": self.initial_deg,
            "start_cycle": self.start_cycle,
            "sample_s": self.sample_s,
            "n": int(v.size),
            "min_deg": float(v.min()),
            "max_deg": float(v.max()),
        }
