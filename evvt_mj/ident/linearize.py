# evvt_mj.ident.linearize: the MuJoCo model's own linearisation, u -> phase, against eq. (40).
"""Linearisation of the physics model: carrier speed command [deg/s] -> cam phase [crank
deg], taken from the MuJoCo model by central finite differences of its step map, and its
comparison with eq. (40) (:func:`evvt_mj.physics.analytic.plant`) discretised the same way.

Method (:func:`linearize`).

* The cam load is switched off (``cam.enabled = False``): the linearisation is that of
  the smooth dynamics about a held state (phase and engine speed held, the governor (35)
  holding the carrier at ring speed).  With the cam load off the dynamics are invariant
  to a rotation of every shaft together, so the linearisation about the moving held
  trajectory is one time-invariant model.
* State x = (qpos [rad], qvel [rad/s] of every joint: ring, carrier, planets, sun) and
  the governor's dynamic entries of ``mjData.userdata`` advanced by the C control
  callback (evvt_mj/mjmodel/csrc/governor.c): the speed-error integral [rad] (UD_INT), the
  derivative filter state [rad/s] (UD_FILT), the speed error at the last update [rad/s]
  (UD_ERR), the command held over the last physics step [rad/s] (UD_UHELD: a command
  change is split over the kick at its instant) and the speeds of the step before
  [rad/s] (UD_VPREV: the history from which the C callbacks extrapolate the dampers' and
  the governor's speeds).  The model has no actuator activations (na = 0).  The other userdata
  entries are not states of the map: the command (UD_CMD) is the input, the
  update time (UD_TIME) is the clock, the anti-windup flag (UD_HOLD) and the cam torque
  (UD_CAM) are recomputed at every step, and the cam sensor's entries are only recorded.
  UD_ERR is overwritten by the first callback of each period (the error is recomputed at
  the period's start), so its column of A is zero: it is kept to show that.
* Input u = the carrier speed command [deg/s] (:meth:`Simulator.set_command`), held over
  one control period ``period_s`` (zero-order hold, default 5 ms = the controllers'
  period); output y = the cam phase [crank deg], eq. (3).
* One map step = ``period_s / timestep`` physics steps (``Simulator.step``) with the
  callbacks installed.  Every evaluation starts from the held state saved with
  ``mj_getState(mjSTATE_INTEGRATION)`` (time, qpos, qvel, ctrl, userdata, warm start),
  perturbed in one component.  A and B are central differences of x after one map step,
  C and D central differences of the phase at the perturbed state itself (mj_forward).
* FD steps (:data:`FD_STEPS`): 1e-4 rad for angles, 1e-2 rad/s for speeds, 1e-4 rad for
  the integral, 1e-2 rad/s for the filter and the error, 1 deg/s for the command.  The
  map is linear over these amplitudes as long as the drive voltage stays inside its
  limit (checked: the anti-windup flag must stay clear) and the phase clear of the end
  stops, so large steps only reduce round-off: much smaller steps leave round-off in A
  that the staircase (tolerance ``tol``) can keep as a spurious second z = 1 pole, and
  smaller still miss (40).

The full model keeps the gear-mesh constraint modes (they decay within a physics step:
poles at z ~ 0) and the absolute-angle mode (a rotation of all shafts: z = 1,
unobservable from the phase).  :func:`evvt_mj.ident.reduction.balanced_truncation`
removes them (staircase, relative tolerance ``tol``; the integrator and the slow governor
pole are kept exactly) and truncates Hankel singular values below ``hsv_rtol`` of the
largest.  ``control.minreal`` would need slycot, which the project does not require.

``evvt linearize`` prints the agreement with (40) (the bench preset against its own
analytic plant): the largest magnitude and phase differences over 0.1-300 rad/s against
the bar (:data:`BAR_DB`, :data:`BAR_DEG`), the poles beside those of (40) and the
integrator gain beside 2 k.  The fast governor pole differs a little from that of (40):
the time stepping is second order (:mod:`evvt_mj.physics.governor`), not exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control as ct
import numpy as np

from ..analysis.lti import response_difference
from .reduction import balanced_truncation

__all__ = [
    "FD_STEPS",
    "Z_NEAR_ZERO",
    "STOP_CLEARANCE_DEG",
    "BAR_DB",
    "BAR_DEG",
    "LinearModel",
    "Comparison",
    "linearize",
    "analytic_discrete",
    "compare_with_plant",
    "comparison_omega",
    "discrete_response",
    "continuous_poles",
    "integrator_gain",
]

#: Central-difference steps per kind of state component (units of that component) and
#: for the command [deg/s].
FD_STEPS = {
    "angle": 1e-4,
    "speed": 1e-2,
    "integral": 1e-4,
    "filter": 1e-2,
    "error": 1e-2,
    "command": 1.0,
}
#: Discrete poles with |z| below this are reported in z only (they decay within a
#: period; log(z)/T would say little): |s| > ln(1e5)/T = 2300 rad/s at T = 5 ms.
Z_NEAR_ZERO = 1e-5
#: The held phase must be this far [crank deg] inside the phasing range: the end stops
#: are one-sided constraints, and the perturbations move the phase by up to ~0.05 deg.
STOP_CLEARANCE_DEG = 1.0
#: The comparison's bar against eq. (40) over 0.1-300 rad/s: magnitude [dB], phase [deg].
BAR_DB, BAR_DEG = 0.5, 3.0


def comparison_omega(n: int = 400) -> np.ndarray:
    """The comparison's frequencies: ``n`` log-spaced from 0.1 to 300 rad/s."""
    return np.logspace(-1.0, math.log10(300.0), n)


def discrete_response(sys, omega) -> np.ndarray:
    """Complex response of a SISO discrete system at z = exp(j omega T), ``omega`` [rad/s]."""
    w = np.asarray(omega, dtype=float)
    return np.asarray(sys.horner(np.exp(1j * w * sys.dt)), dtype=complex)[0, 0]


def continuous_poles(poles_z, dt: float) -> np.ndarray:
    """log(z)/T [rad/s] of the discrete poles with |z| >= :data:`Z_NEAR_ZERO`."""
    z = np.asarray(poles_z, dtype=complex)
    z = z[np.abs(z) >= Z_NEAR_ZERO]
    s = np.log(z) / dt
    return s[np.argsort(-s.real)]


def integrator_gain(sys) -> tuple[complex, float]:
    """(pole nearest z = 1, lim (z - 1) H(z) / T) of a SISO discrete state space: the
    residue of that pole over T, i.e. the phase rate [crank deg/s] per deg/s of command
    (the velocity gain 2 k of eqs. (5), (40) for a governor with integral action)."""
    A, B, C = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C))
    ev, V = np.linalg.eig(A)
    i = int(np.argmin(np.abs(ev - 1.0)))
    w = np.linalg.solve(V, B)[i, 0]
    return complex(ev[i]), float(np.real((C @ V[:, i])[0] * w) / sys.dt)


@dataclass(frozen=True)
class LinearModel:
    """The MuJoCo model's linearisation u [deg/s] -> phase [crank deg], discrete (dt =
    ``period_s`` [s], zero-order hold on u).

    ``full``: the finite-difference model on :attr:`state_names` (units
    :attr:`state_units`); ``reduced``: its minimal, truncated part (:func:`linearize`);
    ``hsv``: Hankel singular values of the minimal stable part [crank deg per deg/s]."""

    full: ct.StateSpace
    reduced: ct.StateSpace
    hsv: np.ndarray
    state_names: tuple
    state_units: tuple
    fd_steps: np.ndarray  # per state component, in its unit
    fd_step_command: float  # [deg/s]
    rpm: float  # [rpm]
    phase_deg: float  # [crank deg]
    command_deg_s: float  # held command [deg/s] (= ring speed)
    period_s: float  # [s]
    physics_steps: int  # physics steps per period
    timestep_s: float  # [s]
    preset: str = ""
    notes: dict = field(default_factory=dict)

    @property
    def dt(self) -> float:
        return self.period_s

    @property
    def poles_z(self) -> np.ndarray:
        """Discrete poles of the reduced model, slowest first."""
        z = np.linalg.eigvals(np.asarray(self.reduced.A))
        return z[np.argsort(-np.abs(z))]

    @property
    def poles_s(self) -> np.ndarray:
        """log(z)/T [rad/s] of the reduced model's poles not near z = 0."""
        return continuous_poles(self.poles_z, self.period_s)

    @property
    def integrator(self) -> tuple[complex, float]:
        """(pole nearest z = 1, integrator gain [crank deg/s per deg/s]) of the reduced model."""
        return integrator_gain(self.reduced)

    def response(self, omega, reduced: bool = False) -> np.ndarray:
        """Complex response [crank deg per deg/s] at ``omega`` [rad/s] (full model unless
        ``reduced``)."""
        return discrete_response(self.reduced if reduced else self.full, omega)


@dataclass(frozen=True)
class Comparison:
    """The linearisation against eq. (40) discretised with the same zero-order hold.

    ``max_db``: largest |20 log10 |H/H40|| [dB], ``max_deg``: largest |angle(H/H40)|
    [deg] over ``omega`` [rad/s], at ``at_db``, ``at_deg`` [rad/s]; for the full and the
    reduced model (``reduced_max_db``, ``reduced_max_deg``)."""

    omega: np.ndarray
    identified: np.ndarray  # full model's response [crank deg per deg/s]
    reference: np.ndarray  # (40) c2d zoh
    max_db: float
    max_deg: float
    at_db: float
    at_deg: float
    reduced_max_db: float
    reduced_max_deg: float
    reference_sys: ct.StateSpace
    reference_poles_z: np.ndarray
    reference_poles_s: np.ndarray
    reference_integrator_gain: float
    bar_db: float = BAR_DB
    bar_deg: float = BAR_DEG

    @property
    def passes(self) -> bool:
        return self.max_db <= self.bar_db and self.max_deg <= self.bar_deg


def analytic_discrete(params, period_s: float = 5e-3) -> ct.StateSpace:
    """Eq. (40), :func:`evvt_mj.physics.analytic.plant`, discretised with a zero-order hold at
    ``period_s`` [s]: u [deg/s] -> phase [crank deg]."""
    from ..physics import analytic

    return ct.c2d(ct.ss(analytic.plant(params)), period_s, "zoh")


def compare_with_plant(lin: LinearModel, params=None, omega=None) -> Comparison:
    """Compare ``lin`` with eq. (40) for ``params`` (default the ones it was taken from,
    ``lin.notes['params']``), discretised like it, over ``omega`` [rad/s] (default
    :func:`comparison_omega`, 0.1-300 rad/s)."""
    p = lin.notes["params"] if params is None else params
    w = comparison_omega() if omega is None else np.asarray(omega, dtype=float)
    ref = analytic_discrete(p, lin.period_s)
    h_ref = discrete_response(ref, w)
    h = lin.response(w)
    db, deg = response_difference(h, h_ref)
    rdb, rdeg = response_difference(lin.response(w, reduced=True), h_ref)
    zr = np.linalg.eigvals(np.asarray(ref.A))
    zr = zr[np.argsort(-np.abs(zr))]
    return Comparison(
        w,
        h,
        h_ref,
        float(db.max()),
        float(deg.max()),
        float(w[db.argmax()]),
        float(w[deg.argmax()]),
        float(rdb.max()),
        float(rdeg.max()),
        ref,
        zr,
        continuous_poles(zr, lin.period_s),
        integrator_gain(ref)[1],
    )


def _names(m):
    import mujoco

    joints = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    names = [f"qpos[{n}]" for n in joints] + [f"qvel[{n}]" for n in joints]
    units = ["rad"] * m.nq + ["rad/s"] * m.nv
    steps = [FD_STEPS["angle"]] * m.nq + [FD_STEPS["speed"]] * m.nv
    names += ["governor integral", "governor filter", "governor error", "command held"]
    units += ["rad", "rad/s", "rad/s", "rad/s"]
    steps += [FD_STEPS["integral"], FD_STEPS["filter"], FD_STEPS["error"], FD_STEPS["speed"]]
    names += [f"qvel before[{n}]" for n in joints]
    units += ["rad/s"] * m.nv
    steps += [FD_STEPS["speed"]] * m.nv
    return tuple(names), tuple(units), np.array(steps)


def _stop_active(d) -> bool:
    import mujoco

    limits = (mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON, mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT)
    return any(d.efc_type[i] in limits for i in range(d.nefc))


def linearize(
    params=None,
    rpm: float = 1500.0,
    phase_deg: float | None = None,
    period_s: float = 5e-3,
    *,
    preset: str = "",
    tol: float = 1e-7,
    hsv_rtol: float = 1e-6,
) -> LinearModel:
    """The MuJoCo model's linearisation u -> phase about a held state (module docstring).

    Parameters
    ----------
    params : EVVTParams, optional
        Default :func:`evvt_mj.params.presets.paper`.  Linearised with ``cam.enabled = False``;
        the governor must be enabled (u is its speed command).
    rpm : float
        Engine speed [rpm] held (ring at half crank speed).
    phase_deg : float, optional
        Cam phase held [crank deg], at least :data:`STOP_CLEARANCE_DEG` (1 crank deg)
        inside the phasing range (the end stops are not linear); default mid-range.
    period_s : float
        Zero-order-hold period [s] of u = the discrete model's dt; a whole number of
        physics steps.
    preset : str
        A name kept for reports.
    tol : float
        Relative rank tolerance of the staircase that removes the uncontrollable and
        unobservable modes (:func:`balanced_truncation`).
    hsv_rtol : float
        Stable modes whose Hankel singular value is below ``hsv_rtol`` times the largest
        are truncated.

    Returns
    -------
    LinearModel
        Discrete, dt = ``period_s``; u [deg/s] -> phase [crank deg].

    Raises
    ------
    ValueError
        Bad ``rpm``, ``phase_deg`` or ``period_s``; the governor off; the phase at an end
        stop; the drive voltage at its limit (the anti-windup flag set) in any evaluation.
    """
    import mujoco

    from ..mjmodel.native import UD_CMD, UD_ERR, UD_FILT, UD_HOLD, UD_INT, UD_UHELD, UD_VPREV
    from ..params.presets import paper
    from ..sim.simulator import Simulator

    p0 = paper() if params is None else params
    if not p0.governor.enabled:
        raise ValueError(
            "governor.enabled = False: the linearisation's input is the "
            "governor's speed command [deg/s]"
        )
    p = p0.replace(cam__enabled=False)
    rng, gap = p.gears.phasing_range_deg, STOP_CLEARANCE_DEG
    if phase_deg is not None and not gap <= phase_deg <= rng - gap:
        raise ValueError(
            f"phase_deg = {phase_deg!r}: must be at least {gap:g} crank deg inside "
            f"the phasing range, {gap:g} .. {rng - gap:g} crank deg (the end stops "
            "are not linear)"
        )
    if not (isinstance(period_s, (int, float)) and math.isfinite(period_s) and period_s > 0):
        raise ValueError(f"period_s = {period_s!r}: must be a finite number > 0 [s]")
    sim = Simulator(p)
    m, d = sim.model, sim.data
    dt = float(m.opt.timestep)
    n = sim.steps_in(period_s)
    if n < 1 or abs(n * dt - period_s) > 1e-9 * period_s + 1e-12:
        raise ValueError(
            f"period_s = {period_s!r}: must be a whole number (>= 1) of physics steps of {dt:g} s"
        )
    if m.nq != m.nv or m.na:
        raise RuntimeError("linearize: expects hinge joints only (nq = nv) and no activations")
    names, units, hx = _names(m)
    ud_idx = np.array([UD_INT, UD_FILT, UD_ERR, UD_UHELD] + list(range(UD_VPREV, UD_VPREV + m.nv)))
    nq, nv = m.nq, m.nv
    nx = nq + nv + len(ud_idx)
    hu = FD_STEPS["command"]
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    with sim.installed():
        sim.reset(phase_deg, rpm)  # ValueError for a phase / rpm out of range
        if _stop_active(d):
            raise ValueError(
                f"phase_deg = {sim.phase_deg():g}: an end stop is active; the "
                "linearisation needs a phase inside the range"
            )
        phase0 = sim.phase_deg()
        u0 = math.degrees(d.userdata[UD_CMD])
        s0 = np.empty(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, s0, spec)
        x0 = np.concatenate([d.qpos, d.qvel, d.userdata[ud_idx]])

        def put(x, u):
            mujoco.mj_setState(m, d, s0, spec)
            d.qpos[:] = x[:nq]
            d.qvel[:] = x[nq : nq + nv]
            d.userdata[ud_idx] = x[nq + nv :]
            d.userdata[UD_CMD] = math.radians(u)

        def step_map(x, u):
            put(x, u)
            sim.step(n)
            if _stop_active(d):
                raise ValueError(f"phase_deg = {phase0:g}: a perturbation reached an end stop")
            if d.userdata[UD_HOLD] != 0.0:
                raise ValueError(
                    f"rpm = {rpm:g}: the drive voltage reaches its limit "
                    f"({sim.health.voltage_limit:.4g} V) near the held state; no linearisation "
                    "of the unsaturated loop"
                )
            return np.concatenate([d.qpos, d.qvel, d.userdata[ud_idx]])

        def output(x, u):
            put(x, u)
            sim.forward()
            return sim.phase_deg()

        A, B = np.zeros((nx, nx)), np.zeros((nx, 1))
        C, D = np.zeros((1, nx)), np.zeros((1, 1))
        for i in range(nx + 1):
            if i < nx:
                e = np.zeros(nx)
                e[i] = hx[i]
                plus, minus, h = (x0 + e, u0), (x0 - e, u0), hx[i]
            else:
                plus, minus, h = (x0, u0 + hu), (x0, u0 - hu), hu
            col = (step_map(*plus) - step_map(*minus)) / (2.0 * h)
            out = (output(*plus) - output(*minus)) / (2.0 * h)
            if i < nx:
                A[:, i], C[0, i] = col, out
            else:
                B[:, 0], D[0, 0] = col, out
        mujoco.mj_setState(m, d, s0, spec)
        sim.forward()
    full = ct.ss(A, B, C, D, period_s)
    minimal, hsv = balanced_truncation(full, tol=tol)
    n_slow = minimal.nstates - hsv.size
    keep = int(np.count_nonzero(hsv > hsv_rtol * hsv[0])) if hsv.size else 0
    reduced = (
        balanced_truncation(full, order=n_slow + keep, tol=tol)[0] if keep < hsv.size else minimal
    )
    return LinearModel(
        full,
        reduced,
        hsv,
        names,
        units,
        hx,
        hu,
        float(rpm if rpm else 0.0),
        phase0,
        u0,
        float(period_s),
        n,
        dt,
        preset,
        {
            "params": p0,
            "cam_enabled": False,
            "tol": tol,
            "hsv_rtol": hsv_rtol,
            "slow_states": n_slow,
            "minimal_states": minimal.nstates,
        },
    )
