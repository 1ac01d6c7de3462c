# controllers.linear: linear feedback controllers sampled with python-control.
"""Linear feedback on the phase error: :class:`DiscreteTF`, :class:`PD`, :class:`Proportional`.

Every continuous-time law is discretised by python-control (``ct.sample_system``) at
the control period with a chosen method and realised as a discrete state-space
system; nothing here re-implements a discretisation rule.  Inputs are phase errors
e = reference - measured [crank deg]; outputs are carrier speed command deviations
[deg/s] (add :class:`controllers.RingSpeed` for the total command).

The laws of the built-in presets, as python-control samples and realises them, are a
table (:mod:`controllers._sampled`, written and checked by :mod:`controllers.sampletable`):
a law built by its parameters (:meth:`DiscreteTF.from_coefficients`, :class:`PD`,
:class:`controllers.ReferenceSlope`) whose parameters, method and period are in the table
is stepped with the table's coefficients, and python-control is imported only when
another law is sampled or a python-control system of it is asked for.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import numbers
import warnings
from typing import TYPE_CHECKING

import numpy as np

from . import _sampled
from .base import DEFAULT_PERIOD_S, Controller, check_finite, check_nonneg, check_positive, error

if TYPE_CHECKING:  # python-control loads only where a law is sampled
    import control as ct


def _control():
    """python-control, imported where a law is sampled (not when the package loads: the
    command line's parser and --help stay light)."""
    import control

    return control


__all__ = ["DiscreteTF", "PD", "Proportional", "filtered_derivative"]

#: |z - 1| below which a discrete pole counts as an integrator (see DiscreteTF.reset).
INTEGRATOR_TOL = 1e-9

_DERIVATIVE_ON = ("error", "measurement")


@functools.cache
def _accepted_method(method: str) -> bool:
    if method in _TABLE_METHODS:  # python-control sampled the table with it
        return True
    ct = _control()
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            ct.sample_system(ct.tf([1.0], [1.0, 1.0]), 1.0, method=method)
    except (ValueError, TypeError, NotImplementedError) as exc:
        raise ValueError(
            f"method = {method!r}: not a discretisation method python-control's "
            f"sample_system accepts without further arguments ({exc})"
        ) from None
    return True


def check_method(method) -> str:
    """Return ``method`` if ``ct.sample_system`` accepts it, else raise ValueError.

    Accepted in python-control 0.10.x: ``"zoh"``, ``"foh"``, ``"tustin"``
    (= ``"bilinear"``), ``"euler"``, ``"backward_diff"``, ``"impulse"`` (strictly
    proper systems only), ``"matched"``; ``"gbt"`` needs an ``alpha`` and is refused.
    """
    if not isinstance(method, str):
        raise ValueError(f"method = {method!r}: must be a string naming a discretisation method")
    _accepted_method(method)
    return method


def filtered_derivative(tau_s: float, period_s: float) -> ct.TransferFunction:
    """The derivative used by this package: s / (tau s + 1), or a backward difference.

    Parameters
    ----------
    tau_s : float
        Filter time constant [s], >= 0.  With ``tau_s > 0`` the continuous-time
        s / (tau_s s + 1) of eq. (38) is returned, to be sampled by the caller.
        With ``tau_s == 0`` (an improper pure derivative, which python-control cannot
        sample) the discrete backward difference (z - 1) / (T z) with T = period_s is
        returned.
    period_s : float
        Sample time T [s], > 0 (used only for ``tau_s == 0``).

    Returns
    -------
    control.TransferFunction
        Continuous (dt = 0) for ``tau_s > 0``, discrete (dt = period_s) for ``tau_s == 0``;
        [1/s].

    Notes
    -----
    With the Tustin method and ``tau_s = period_s / 2`` the sampled filter is exactly
    the backward difference: its pole lands at z = 0.
    """
    ct = _control()
    tau = check_nonneg("tau_s", tau_s)
    period = check_positive("period_s", period_s)
    if tau > 0:
        return ct.tf([1.0, 0.0], [tau, 1.0])
    return ct.tf([1.0, -1.0], [period, 0.0], dt=period)


def _is_static(sys) -> bool:
    ct = _control()
    return ct.poles(sys).size == 0


def _describe(sys) -> str:
    ct = _control()
    if isinstance(sys, ct.TransferFunction):
        return _describe_tf(np.asarray(sys.num[0][0]).tolist(), np.asarray(sys.den[0][0]).tolist())
    return f"<{type(sys).__name__} with {sys.nstates} states>"


def _describe_tf(num: list, den: list) -> str:
    return f"num {num} / den {den}"


#: The discretisation methods of the table's entries.
_TABLE_METHODS = frozenset(entry["method"] for entry in _sampled.TABLE.values())


def build_law(law: tuple):
    """The python-control system of a law given by its parameters.

    Parameters
    ----------
    law : tuple
        ``("tf", num, den)``: K(s) = num(s) / den(s), coefficients in descending powers
        of s (as :meth:`DiscreteTF.from_coefficients`);
        ``("derivative", tau_s, period_s)``: :func:`filtered_derivative` [1/s];
        ``("pd", kp, kd, tau_s, period_s, on)``: the law :class:`PD` samples,
        kp + kd D (``on = "error"``) or kd D (``on = "measurement"``), D the
        :func:`filtered_derivative` ([deg/s per crank deg], [-], [s], [s]).

    Returns
    -------
    control.TransferFunction
        Continuous, or discrete (dt = period_s) where the derivative is the backward
        difference (``tau_s == 0``).
    """
    kind, *args = law
    if kind == "tf":
        num, den = args
        return _control().tf(list(num), list(den))
    if kind == "derivative":
        return filtered_derivative(*args)
    if kind == "pd":
        kp, kd, tau_s, period_s, on = args
        deriv = filtered_derivative(tau_s, period_s)
        return kp + kd * deriv if on == "error" else kd * deriv
    raise ValueError(f"law = {law!r}: the kind must be one of ['tf', 'derivative', 'pd']")


def _canonical(value):
    """``value`` with every real number as a float, sequences as tuples; None if it holds
    anything other than real numbers, strings and sequences of them."""
    kind = type(value)
    if kind is float or kind is str:  # the common cases first
        return value
    if kind is tuple:
        items = tuple(_canonical(v) for v in value)
        return None if any(v is None for v in items) else items
    if isinstance(value, str):
        return value
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, (tuple, list, np.ndarray)):
        items = tuple(_canonical(v) for v in value)
        return None if any(v is None for v in items) else items
    return None


def law_key(law: tuple, method: str, period_s: float) -> str | None:
    """The table's key of a law sampled with ``method`` at ``period_s`` [s]: the ``repr``
    of the tuple (law, method, period_s) with every number a float (a float's repr is
    exact); None if the law holds anything other than numbers and strings."""
    key = _canonical((tuple(law), method, period_s))
    return None if key is None else repr(key)


@functools.lru_cache(maxsize=1)
def _slycot_present() -> bool:
    # python-control realises transfer functions with slycot when it is installed (the
    # table holds its scipy realisation)
    return importlib.util.find_spec("slycot") is not None


def _table_entry(law: tuple, method: str, period_s: float) -> dict | None:
    key = law_key(law, method, period_s)
    if key is None or key not in _sampled.TABLE or _slycot_present():
        return None
    return _sampled.TABLE[key]


_TABLE_ARRAYS: dict = {}  # id of a table entry -> (the entry, its arrays, ...)


def _table_arrays(entry: dict) -> tuple:
    """The realisation ``A, B, C, D`` of a table entry as float arrays, made once and
    read-only (every law stepped with that entry shares them), whether it integrates (a
    pole at z = 1, :data:`INTEGRATOR_TOL`) and its steady states solved so far (input ->
    state, :meth:`DiscreteTF.settle`)."""
    out = _TABLE_ARRAYS.get(id(entry))
    if out is None or out[0] is not entry:  # (the entry is kept: its id stays its own)
        arrays = [np.array(entry[m], dtype=float) for m in "ABCD"]
        for a in arrays:
            a.flags.writeable = False
        A = arrays[0]
        out = _TABLE_ARRAYS[id(entry)] = (
            entry,
            *arrays,
            _integrating(A),
            {},
        )
    return out[1:]


#: Steady states a table law keeps (:meth:`DiscreteTF.settle`; more clear them).
SETTLED_CACHE_SIZE = 64


def _four_state_sums(A: tuple, c: tuple, x) -> tuple:
    """``(C x, A x)`` of a four-state realisation in plain floats (``A`` four rows of
    four, ``c`` and ``x`` four numbers), each sum taken left to right: the same numbers on
    every machine (numpy's sums follow its BLAS kernel's order, which can differ), without
    numpy's per-call cost."""
    x0, x1, x2, x3 = x
    c0, c1, c2, c3 = c
    cx = c0 * x0 + c1 * x1 + c2 * x2 + c3 * x3
    r0, r1, r2, r3 = A
    return cx, (
        r0[0] * x0 + r0[1] * x1 + r0[2] * x2 + r0[3] * x3,
        r1[0] * x0 + r1[1] * x1 + r1[2] * x2 + r1[3] * x3,
        r2[0] * x0 + r2[1] * x1 + r2[2] * x2 + r2[3] * x3,
        r3[0] * x0 + r3[1] * x1 + r3[2] * x2 + r3[3] * x3,
    )


def _integrating(A: np.ndarray) -> bool:
    """True if the state matrix ``A`` has a pole at z = 1 (|z - 1| < INTEGRATOR_TOL)."""
    return bool(A.shape[0] and np.any(np.abs(np.linalg.eigvals(A) - 1.0) < INTEGRATOR_TOL))


class DiscreteTF(Controller):
    """A SISO linear law from the error [deg] to a command [deg/s], sampled and stepped.

    The continuous system is sampled with ``ct.sample_system(sys, period_s, method)``
    and realised as ``ct.ss`` of the sampled system, then stepped as
    y_k = C x_k + D u_k, x_{k+1} = A x_k + B u_k, output ``gain * y_k``.

    Parameters
    ----------
    sys : control.TransferFunction or control.StateSpace
        SISO and proper.  Continuous time (dt = 0): sampled here.  Already discrete:
        used as is; its dt must equal ``period_s`` and ``method`` is then unused.
        Input: error e [crank deg]; output: command [deg/s] (or in the unit of
        ``sys``, converted by ``gain``).
    period_s : float, optional
        Sample time [s], > 0.
    method : str, optional
        Any method ``ct.sample_system`` accepts on its own (see :func:`check_method`).
        Default Tustin.
    gain : float, optional
        Finite factor applied to the output (e.g. ``DEG_S_PER_KRPM`` for the bench
        laws (59)-(60)); not included in :attr:`continuous` / :attr:`discrete`.
    name : str, optional
        Label used in ``repr``.

    Attributes
    ----------
    continuous : control.LTI or None
        The system as given (None if it was given in discrete time).
    discrete : control.LTI
        The sampled system (dt = period_s).
    state_space : control.StateSpace
        ``ct.ss(discrete)``, the realisation that is stepped.
    law : tuple or None
        The law's parameters (see :func:`build_law`) of one built by :meth:`from_law`;
        None for one built from a system.
    integrating : bool
        True if the realisation has a pole at z = 1 (|z - 1| < INTEGRATOR_TOL).

    Notes
    -----
    A static gain (no poles) is sampled in state-space form: python-control 0.10.2
    returns (k z - k)/(z - 1) for a sampled static transfer function, whose
    uncancelled pole at z = 1 would be a spurious, unobservable integrator.
    """

    def __init__(
        self,
        sys,
        period_s: float = DEFAULT_PERIOD_S,
        method: str = "tustin",
        gain: float = 1.0,
        name: str | None = None,
    ):
        ct = _control()
        self._setup(period_s, method, gain, name)
        if not isinstance(sys, (ct.TransferFunction, ct.StateSpace)):
            raise ValueError(
                f"sys = {sys!r}: must be a control.TransferFunction or control.StateSpace"
            )
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ValueError(f"sys = {sys.ninputs} inputs x {sys.noutputs} outputs: must be SISO")
        self._systems = self._sample_systems(sys)
        ss = self._systems[2]
        A, B, C, D = (np.asarray(m, dtype=float) for m in (ss.A, ss.B, ss.C, ss.D))
        if not all(np.all(np.isfinite(m)) for m in (A, B, C, D)):
            raise ValueError(
                f"method = {self.method!r}: sampling sys = {_describe(sys)} gave non-finite "
                "coefficients"
            )
        self._realise(A, B, C, D)

    def _setup(self, period_s, method, gain, name) -> None:
        Controller.__init__(self, period_s)
        self.method = check_method(method)
        self.gain = check_finite("gain", gain)
        self.name = name
        self.law = None
        self._table_tf = None

    def _sample_systems(self, sys) -> tuple:
        """(continuous or None, discrete, state space) of ``sys``, checked and sampled."""
        ct = _control()
        if ct.isdtime(sys, strict=True):
            if sys.dt is True or not math.isclose(sys.dt, self.period_s, rel_tol=1e-9):
                raise ValueError(
                    f"sys.dt = {sys.dt!r}: a discrete sys must have dt = "
                    f"period_s = {self.period_s!r}"
                )
            continuous, discrete = None, sys
        else:
            if isinstance(sys, ct.TransferFunction):
                num = np.trim_zeros(np.asarray(sys.num[0][0], float), "f")
                den = np.trim_zeros(np.asarray(sys.den[0][0], float), "f")
                if num.size > den.size:
                    raise ValueError(
                        f"sys = {_describe(sys)}: improper (numerator degree > denominator "
                        "degree); python-control cannot sample it"
                    )
            continuous, discrete = sys, self._sample(sys)
        return continuous, discrete, ct.ss(discrete)

    def _realise(self, A, B, C, D, integrating: bool | None = None, settled=None) -> None:
        """Step the realisation x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k (float arrays);
        ``integrating``: whether A has a pole at z = 1, if known; ``settled``: the
        steady states solved for these (shared, read-only) arrays, a dict to keep them."""
        self._A, self._b, self._c, self._d = A, B[:, 0], C[0, :], float(D[0, 0])
        self._settled = settled
        n = A.shape[0]
        self.integrating = _integrating(A) if integrating is None else integrating
        self._x = np.zeros(n)
        # one state (the feedforward filter, PD): the same products and sums in floats,
        # without numpy's per-call cost
        self._one = (float(A[0, 0]), float(B[0, 0]), float(C[0, 0])) if n == 1 else None
        # four states (the OCC laws of the presets): plain floats too, each sum left to
        # right (the state then a list)
        if n == 4:
            self._four = (tuple(map(tuple, A.tolist())), tuple(self._b.tolist()))
            self._cl = tuple(self._c.tolist())
            self._x = [0.0] * 4
        else:
            self._four = None
        self._ax, self._bu = np.empty(n), np.empty(n)  # buffers of step()

    @classmethod
    def from_law(
        cls,
        law: tuple,
        period_s: float = DEFAULT_PERIOD_S,
        method: str = "tustin",
        gain: float = 1.0,
        name: str | None = None,
    ) -> DiscreteTF:
        """Build the law given by its parameters (see :func:`build_law`), sampled.

        A law whose parameters, ``method`` and ``period_s`` are in the table of the
        built-in presets (:mod:`controllers._sampled`) is stepped with the table's
        coefficients, which are python-control's (``ct.ss`` of ``ct.sample_system``, the
        same as :class:`DiscreteTF` of :func:`build_law`, bit for bit); python-control is
        then imported only if :attr:`continuous`, :attr:`discrete` or
        :attr:`state_space` is asked for.  Any other law is sampled by python-control here.

        Parameters
        ----------
        law : tuple
            As for :func:`build_law`.
        period_s, method, gain, name
            As for :class:`DiscreteTF`.
        """
        entry = _table_entry(law, method, period_s)
        if entry is None:
            self = cls(build_law(law), period_s=period_s, method=method, gain=gain, name=name)
        else:
            self = cls.__new__(cls)
            self._setup(period_s, method, gain, name)
            self._systems = None  # python-control's systems on first use
            self._table_tf = (entry["num"], entry["den"])
            self._realise(*_table_arrays(entry))
        self.law = tuple(law)
        return self

    def _lazy_systems(self) -> tuple:
        if self._systems is None:
            self._systems = self._sample_systems(build_law(self.law))
        return self._systems

    @property
    def continuous(self):
        """The system as given or built (control.LTI; None if given in discrete time)."""
        return self._lazy_systems()[0]

    @property
    def discrete(self):
        """The sampled system (control.LTI, dt = period_s)."""
        return self._lazy_systems()[1]

    @property
    def state_space(self):
        """``ct.ss(discrete)`` (control.StateSpace), the realisation that is stepped."""
        return self._lazy_systems()[2]

    def _sample(self, sys):
        ct = _control()
        src = ct.ss(sys) if _is_static(sys) else sys
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore", RuntimeWarning)
                out = ct.sample_system(src, self.period_s, method=self.method)
        except ValueError as exc:
            raise ValueError(
                f"method = {self.method!r}: python-control cannot sample "
                f"sys = {_describe(sys)} with it ({exc})"
            ) from None
        return ct.tf(out) if src is not sys else out

    @classmethod
    def from_coefficients(
        cls,
        num,
        den,
        period_s: float = DEFAULT_PERIOD_S,
        method: str = "tustin",
        gain: float = 1.0,
        name: str | None = None,
    ) -> DiscreteTF:
        """Build from continuous-time polynomial coefficients (highest power of s first).

        Parameters
        ----------
        num, den : sequence of float
            Numerator and denominator of K(s).
        period_s, method, gain, name
            As for :class:`DiscreteTF`.
        """
        return cls.from_law(
            ("tf", num, den), period_s=period_s, method=method, gain=gain, name=name
        )

    @property
    def state(self) -> np.ndarray:
        """Copy of the current state vector x_k [-]."""
        return np.array(self._x, dtype=float)

    def settle(self, u0: float) -> None:
        """Set x to the steady state for an input held at ``u0`` for ever.

        Solves (I - A) x = B u0.  If the realisation has a pole at z = 1 (an
        integrator) there is no such state for u0 != 0 and x is set to 0: the first
        output is then D u0 and the integral starts from zero.
        """
        u0 = float(u0)
        n = self._A.shape[0]
        if self.integrating or n == 0:
            x = np.zeros(n)
        elif n == 1 and 1.0 - self._one[0] == 1.0:
            # a pole at z = 0 (the backward difference, a Tustin filter at tau = T/2): the
            # solve divides B u0 by 1 - A = 1, so x = B u0 exactly
            x = np.array([self._one[1] * u0])
        else:
            x = self._solve(u0)
        self._x = x.tolist() if self._four is not None else x

    def _solve(self, u0: float) -> np.ndarray:
        """(I - A) x = B u0 solved by numpy, once per input [crank deg] for a table law's
        shared arrays (the same solve, the same state: kept with them)."""
        kept = self._settled
        key = (u0, math.copysign(1.0, u0))  # +0.0 and -0.0 apart
        if kept is not None and key in kept:
            return kept[key].copy()
        x = np.linalg.solve(np.eye(len(self._b)) - self._A, self._b * u0)
        if kept is not None and math.isfinite(u0):
            if len(kept) >= SETTLED_CACHE_SIZE:
                kept.clear()
            kept[key] = x.copy()
        return x

    def step(self, u: float) -> float:
        """Output for input ``u`` at this sample, then advance the state; returns gain * y."""
        u = float(u)
        if self._one is not None:
            a, b, c = self._one
            x = float(self._x[0])
            y = c * x + self._d * u
            self._x[0] = a * x + b * u
            return self.gain * y
        if self._four is not None:  # plain floats, each sum left to right
            A, (b0, b1, b2, b3) = self._four
            cx, (y0, y1, y2, y3) = _four_state_sums(A, self._cl, self._x)
            self._x = [y0 + b0 * u, y1 + b1 * u, y2 + b2 * u, y3 + b3 * u]
            return self.gain * (cx + self._d * u)
        # y = C x + D u, x <- A x + B u: numpy's products and sums, into buffers
        y = float(self._c.dot(self._x)) + self._d * u
        self._A.dot(self._x, out=self._ax)
        np.multiply(self._b, u, out=self._bu)
        np.add(self._ax, self._bu, out=self._x)
        return self.gain * y

    def reset(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Steady state for the error held at reference - measured (see :meth:`settle`)."""
        self.settle(error(reference_deg, measured_deg))

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Step with e = reference - measured; returns gain * y [deg/s]."""
        return self.step(error(reference_deg, measured_deg))

    def __repr__(self) -> str:
        label = f"{self.name!r}, " if self.name else ""
        sys = _describe_tf(*self._table_tf) if self._systems is None else _describe(self.discrete)
        return (
            f"DiscreteTF({label}{sys}, period_s={self.period_s!r}, "
            f"method={self.method!r}, gain={self.gain!r})"
        )


class Proportional(Controller):
    """Proportional feedback u = kp e.

    Parameters
    ----------
    kp : float
        Gain [deg/s per crank deg], finite.
    period_s : float, optional
        Sample time [s], > 0.
    """

    def __init__(self, kp: float, period_s: float = DEFAULT_PERIOD_S):
        super().__init__(period_s)
        self.kp = check_finite("kp", kp)

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Return kp (reference - measured) [deg/s]."""
        return self.kp * float(error(reference_deg, measured_deg))

    def __repr__(self) -> str:
        return f"Proportional(kp={self.kp!r}, period_s={self.period_s!r})"


class PD(Controller):
    """PD feedback of eq. (39) with a proper (filtered or differenced) derivative.

    u = kp e + kd D[v], with D the derivative of :func:`filtered_derivative`:
    s / (tau_s s + 1) sampled with ``method`` for ``tau_s > 0``, the backward
    difference (v_k - v_{k-1}) / period_s for ``tau_s == 0``.

    Parameters
    ----------
    kp : float
        Proportional gain [deg/s per crank deg], finite.
    kd : float
        Derivative gain [deg/s per (crank deg/s)] = [-], finite.
    period_s : float, optional
        Sample time T [s], > 0.
    tau_s : float or None, optional
        Derivative filter time constant [s], >= 0.  None (default) means T / 2: a
        filter pole at 2/T rad/s (400 rad/s at 5 ms), for which the Tustin-sampled
        filter is exactly the backward difference (discrete pole at z = 0).
    method : str, optional
        Discretisation method for ``tau_s > 0`` (see :func:`check_method`); unused for
        ``tau_s == 0``.
    on : {"error", "measurement"}, optional
        Signal v that is differentiated: the error e ("error"; the whole
        kp + kd s/(tau_s s + 1) is sampled as one system), or -measured
        ("measurement": no derivative kick when the reference steps; the
        proportional term still acts on e).

    Attributes
    ----------
    discrete_tf : DiscreteTF
        The whole PD (on="error") or the derivative term kd D only (on="measurement").
    """

    def __init__(
        self,
        kp: float,
        kd: float,
        period_s: float = DEFAULT_PERIOD_S,
        tau_s: float | None = None,
        method: str = "tustin",
        on: str = "error",
    ):
        super().__init__(period_s)
        self.kp = check_finite("kp", kp)
        self.kd = check_finite("kd", kd)
        self.tau_s = self.period_s / 2 if tau_s is None else check_nonneg("tau_s", tau_s)
        self.method = check_method(method)
        if on not in _DERIVATIVE_ON:
            raise ValueError(f"on = {on!r}: must be one of {list(_DERIVATIVE_ON)}")
        self.on = on
        self.discrete_tf = DiscreteTF.from_law(
            ("pd", self.kp, self.kd, self.tau_s, self.period_s, on),
            self.period_s,
            self.method,
            name=f"PD on {on}",
        )

    def _v(self, reference_deg, measured_deg):
        return error(reference_deg, measured_deg) if self.on == "error" else -measured_deg

    def reset(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Steady state for the held inputs: no derivative kick on the first update."""
        self.discrete_tf.settle(self._v(reference_deg, measured_deg))

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        """Return kp e + kd D[v], the command [deg/s]."""
        out = self.discrete_tf.step(self._v(reference_deg, measured_deg))
        if self.on == "measurement":
            out += self.kp * float(error(reference_deg, measured_deg))
        return out

    def __repr__(self) -> str:
        return (
            f"PD(kp={self.kp!r}, kd={self.kd!r}, period_s={self.period_s!r}, tau_s={self.tau_s!r}, "
            f"method={self.method!r}, on={self.on!r})"
        )
