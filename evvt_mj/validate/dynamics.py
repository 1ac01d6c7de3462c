# evvt_mj.validate.dynamics: the transfer functions and the time responses.
"""Eqs. (33), (34), (40) as printed; the open-loop steps (19), (20); the governor loop
T(s) and the plant (40) in time; timestep convergence."""

from __future__ import annotations

import control as ct
import numpy as np

from ..params.groups import EVVTParams
from ..params.presets import paper
from ..physics import analytic
from ..sim.simulator import Simulator
from .rows import SIG_TOL, Row, _abs, _per_s, _phasing, _rel, _sig

__all__ = [
    "check_paper_transfer_functions",
    "check_open_loop_steps",
    "check_governor_loop",
    "check_timestep_convergence",
]


# -- eqs. (33), (34), (40): the preset reproduces the paper's printed numbers -------------
#: Largest deviation of eq. (40)'s printed 0/1 entries (A rows 2-4, B, D) from the
#: companion form: numpy.allclose's default atol.
SHAPE_TOL = 1e-8


def check_paper_transfer_functions(p: EVVTParams | None = None) -> list[Row]:
    """Ge (33), Gm (34) and the state-space plant (40) from the paper preset, against the
    coefficients the paper prints, one row per coefficient.  Reference: the printed number
    rounded to 4 significant digits; model: the preset's, rounded the same way; error:
    relative (0 = equal).  Ge and Gm are written as gain / (tau s + 1).  Eq. (40)'s printed
    zeros A[0,3] and C[0,0] are compared unrounded (A[0,3] absolute, C[0,0] relative to
    the printed C[0,1]), and its companion form (A rows 2-4, B, D) absolutely.  Units of
    (40): input carrier speed deg/s, output crank deg, B = [1, 0, 0, 0]."""
    p = paper() if p is None else p
    rows = []

    def sig_row(check, what, printed, ours, unit):
        a, b = _sig(printed), _sig(ours)
        rows.append(_rel(check, f"{what}, 4 sig. digits", a, b, a, SIG_TOL, unit))

    for check, sys, gain, tau, unit in (
        ("eq. (33) Ge", analytic.Ge(p), 45.0, 0.2, "rad/s/V"),
        ("eq. (34) Gm", analytic.Gm(p), -5.0, 0.2, "rad/s/(N m)"),
    ):
        n = np.atleast_1d(np.squeeze(sys.num[0][0]))
        d = np.atleast_1d(np.squeeze(sys.den[0][0]))
        n, d = n / d[-1], d / d[-1]  # gain/(tau s + 1): divide by the constant term
        sig_row(check, "gain", gain, n[0], unit)
        sig_row(check, "time constant tau", tau, d[0], "s")
    ss = analytic.plant_ss(p)
    check = "eq. (40) plant"
    for j, printed in enumerate([-1455, -23023, -2250]):
        sig_row(check, f"A[0,{j}]", printed, ss.A[0][j], _per_s(j + 1))
    rows.append(_abs(check, "A[0,3] (printed 0)", 0.0, ss.A[0][3], SIG_TOL, "1/s^4"))
    rows.append(
        _rel(
            check,
            "C[0,0] (printed 0), relative to the printed C[0,1] = 8100",
            0.0,
            ss.C[0][0],
            8100.0,
            SIG_TOL,
            "-",
        )
    )
    for j, printed in ((1, 8100), (2, 135130), (3, 13500)):
        sig_row(check, f"C[0,{j}]", printed, ss.C[0][j], _per_s(j))
    shape = np.concatenate(
        [(ss.A[1:] - np.eye(4)[:3]).ravel(), (ss.B.ravel() - [1, 0, 0, 0]), np.ravel(ss.D)]
    )
    rows.append(
        _abs(
            check,
            "companion form: A rows 2-4, B, D, max |deviation|",
            0.0,
            float(np.max(np.abs(shape))),
            SHAPE_TOL,
            "-",
        )
    )
    return rows


def _step_dev(t, y, sys, amp):
    """The step response of ``sys`` to ``amp`` on ``t`` against ``y``: (time, analytic,
    ``y``) at the largest |y - analytic|, and the analytic final value."""
    resp = ct.forced_response(sys, T=t, U=np.full_like(t, amp))
    ya = np.asarray(resp.outputs).ravel()
    i = int(np.argmax(np.abs(y - ya)))
    return (float(t[i]), float(ya[i]), float(y[i])), float(ya[-1])


# -- eqs. (19), (20): open-loop steps with the governor off ---------------------------------
def check_open_loop_steps(
    duration=1.0, rpm=1500.0, tol=5e-4, base: EVVTParams | None = None
) -> list[Row]:
    """Governor off, cam profile off: a voltage step against Ge (19) and a load-torque step
    against Gm (20).  Reference: the analytic carrier speed deviation, model: the MuJoCo
    one, both at the time of their largest difference over the run; error: relative to
    the analytic final value.

    The error is the first-order error of MuJoCo's implicit back-EMF in voltage mode (the
    dcmotor's -K^2/R wc, integrated as implicit Euler on the carrier speed): a time
    constant longer by dt/2, a relative error of dt / (2 tau) / e at the response's knee
    (tau = 0.205 s).  The steps themselves enter the first kick as the mean of the old and
    new input (:meth:`evvt_mj.sim.simulator.Simulator.set_voltage`); applied whole, they
    would add a first-order error.  Bar 5e-4.  The bar cannot see an error in B below
    about 0.05 %: :func:`check_reflected_damping` checks the dampers themselves."""
    p = (paper() if base is None else base).replace(governor__enabled=False, cam__enabled=False)
    rows = []
    for name, amp, start in (("eq. (19) Ge", 1e-3, 5.0), ("eq. (20) Gm", 1e-2, 40.0)):
        sim = Simulator(p)
        sim.reset(phase_deg=start, rpm=rpm)
        w0 = sim.carrier_speed()
        v0 = sim.data.ctrl[sim.idx.motor_ctrl]
        if name.endswith("Ge"):
            tr = sim.run(duration, voltage_v=v0 + amp, period_s=1e-3)
            sys = analytic.Ge(p)
        else:
            sim.set_cam_torque_extra(amp)
            tr = sim.run(duration, voltage_v=v0, period_s=1e-3)
            sys = analytic.Gm(p)
        y = tr.carrier_speed_rad_s - w0
        (ti, ya, ym), final = _step_dev(tr.t_s, y, sys, amp)
        step = f"{amp:g} {'V' if 'Ge' in name else 'N m'}"
        rows.append(
            _rel(
                name,
                f"{step} step: speed change at worst t={ti:.3g} s, rel. to final {final:.3g}",
                ya,
                ym,
                final,
                tol,
                "rad/s",
            )
        )
    return rows


# -- governor loop T(s) and plant (40) --------------------------------------------------------
def check_governor_loop(
    duration=1.0,
    rpm=1500.0,
    amp_deg_s=2.0,
    tol_speed=4e-3,
    tol_phase=1e-4,
    base: EVVTParams | None = None,
) -> list[Row]:
    """Governor (35) closed, cam off: a speed-command step of ``amp_deg_s`` against T(s)
    and the phase against (40).  Each row: analytic (reference) and MuJoCo (model) at the
    time of their largest difference over the run; error: the speed relative to the
    analytic final value, the phase absolute [crank deg].  Bars 4e-3 (speed) and 1e-4
    crank deg (phase)."""
    p = (paper() if base is None else base).replace(cam__enabled=False)
    sim = Simulator(p)
    sim.reset(phase_deg=10.0, rpm=rpm)
    w0 = sim.carrier_speed()
    ph0 = sim.phase_deg()
    tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + amp_deg_s, period_s=1e-3)
    y = np.degrees(tr.carrier_speed_rad_s - w0)
    (ts, sa, sm), final = _step_dev(tr.t_s, y, analytic.governor_loop(p), amp_deg_s)
    (tp, pa, pm), _ = _step_dev(tr.t_s, tr.phase_deg - ph0, analytic.plant_ss(p), amp_deg_s)
    step = f"{amp_deg_s:g} deg/s step"
    return [
        _rel(
            "T(s) governor loop",
            f"{step}: speed at worst t={ts:.3g} s, rel. to final {final:.3g}",
            sa,
            sm,
            final,
            tol_speed,
            "deg/s",
        ),
        _abs(
            "eq. (40) plant",
            f"{step}: phase change at worst t={tp:.3g} s",
            pa,
            pm,
            tol_phase,
            "crank deg",
        ),
    ]


# -- timestep convergence -------------------------------------------------------------------------
def check_timestep_convergence(
    dt=None, duration=1.0, tol=5e-3, rpm: float | None = None, base: EVVTParams | None = None
) -> list[Row]:
    """Phase after a 1 s phasing run (cam load on, command ring + 4 deg/s, from 10 to about
    33 crank deg, clear of the end stops) at dt and dt/2; dt defaults to the paper
    preset's SolverParams.timestep (the default step, chosen by
    scripts/timestep_envelope.py over the whole operating envelope).
    Reference: the dt/2 run; model: the dt run; error: absolute [crank deg].  Bar 5e-3
    crank deg."""
    p = paper() if base is None else base
    dt = p.solver.timestep if dt is None else dt
    out = []
    for h in (dt, dt / 2):
        sim = Simulator(p.replace(solver__timestep=h))
        sim.reset(phase_deg=10.0, rpm=rpm)
        tr = sim.run(duration, command_deg_s=sim.ring_speed_deg_s() + _phasing(p, 4.0))
        out.append(tr.phase_deg[-1])
    return [
        _abs(
            "timestep convergence",
            f"phase after {duration:g} s, dt={dt:g} s vs dt/2",
            out[1],
            out[0],
            tol,
            "crank deg",
        )
    ]
