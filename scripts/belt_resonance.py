"""Why does Table 6's closed loop fail behind a soft belt at 1500 rpm and not at 1000 rpm?

The drivetrain study (``evvt reproduce drivetrain``): behind belts of 300 and
1000 N m/rad (the belt's own damping ratio 0.05) the bench loops ((60) P, (59) OCC) at
1500 rpm do not follow Table 6's sinusoids (magnitude ~0.003, the motor at its voltage
limit 42-45 % of the time), at 1000 rpm they do.  This script tests the candidate
mechanisms, each with numbers (bench preset throughout):

1. **A resonance?**  The belt mode (:func:`evvt_mj.physics.belt.belt_mode`, with the oil
   films, the governor's velocity gain and the belt's own damping) against the cam
   torque's harmonics (4 cylinders: orders 4, 8, ... per camshaft turn).
2. **The governor or the outer loop destabilising the belt?**  The poles of the governed
   gear set with the belt (python-control, the linearised gear set of
   :func:`evvt_mj.physics.gearset.gear_set_matrices` with the governor (35)), and the 5 ms P
   and OCC loops' margins and poles with and without the belt.
3. **The cam ripple's mean load** (:func:`evvt_mj.physics.ripple.ripple_load`): the power the
   dampers take out of the ripple, paid by the motor as a mean load.  Formula against
   the simulation (time mean of the applied cam torque over whole camshaft turns, the
   governor holding speed, no outer controller), which damper takes it, and the voltage
   it needs against the drive's headroom (:func:`evvt_mj.physics.ripple.ripple_hold`).
4. **Open loop** at the real voltage limit: does the governor alone lose the phase?
5. **Stiffness thresholds** (formula, and the closed loops at 1 Hz in MuJoCo), and the
   phaser's swing on the ripple (the end stop, the limit at 1000 rpm).
6. **Belt damping**: does it cure it?
7. **Interventions**: the loop with the drive's limit raised by the formula's extra hold
   voltage, and without the cam ripple.

Usage: python scripts/belt_resonance.py [--quick | --no-sim]
(--quick: fewer simulations; --no-sim: the formulas and the linear analysis only)
Headless; prints its findings (about 5 min on one core; --quick about 1 min).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads

import argparse
import math
import sys

import numpy as np


def _params(k, zeta=None, **over):
    from evvt_mj.params.presets import bench
    from evvt_mj.studies.drivetrain import BELT_ZETA, belt_params

    return belt_params(bench(**over), k, BELT_ZETA if zeta is None else zeta)


def _name(k):
    return "rigid" if k is None else f"{k:g}"


# -- 1. the belt mode and the cam harmonics ---------------------------------------
def mode_and_harmonics(ks):
    from evvt_mj.physics.belt import belt_mode
    from evvt_mj.physics.ripple import cam_harmonics, sun_mobility

    print("1. The belt mode against the cam torque's harmonics (bench preset)")
    m, c = cam_harmonics(_params(None))
    a = np.abs(c)
    big = [(int(o), float(x)) for o, x in zip(m, a) if x > 0.05]
    print(
        "   cam torque harmonics per camshaft turn, order: amplitude [N m]: "
        + ", ".join(f"{o}: {x:.2f}" for o, x in big[:10])
    )
    for rpm in (1000, 1500):
        w0 = rpm * math.pi / 60
        print(
            f"   at {rpm} rpm order 4 (the firing frequency, 2 per crank turn) is at "
            f"{4 * w0 / 2 / math.pi:.1f} Hz, order m at m x {w0 / 2 / math.pi:.2f} Hz"
        )
    print(
        "   belt [N m/rad] | mode [Hz] | zeta (films+governor+belt) | poles [rad/s] "
        "| Re Y: peak, half-power band [Hz] | the ripple load's largest orders at 1000 / 1500 rpm"
    )
    f = np.linspace(5, 3000, 2996)
    for k in ks:
        p = _params(k)
        bm = belt_mode(p)
        w, z = bm["omega_rad_s"], bm["zeta"]
        disc = complex(z * z - 1) ** 0.5
        poles = ", ".join(
            f"{q.real:.0f}{q.imag:+.0f}j" if abs(q.imag) > 1e-9 else f"{q.real:.0f}"
            for q in ((-z + disc) * w, (-z - disc) * w)
        )
        re = sun_mobility(p, 2 * math.pi * f).real
        band = f[re >= 0.5 * re.max()]
        tops = []
        for rpm in (1000, 1500):
            w0 = rpm * math.pi / 60
            share = 0.5 * a * a * sun_mobility(p, m * w0).real
            share /= share.sum()
            o = np.argsort(share)[::-1][:3]
            tops.append(
                ", ".join(
                    f"{m[i]} ({m[i] * w0 / 2 / math.pi:.0f} Hz) {100 * share[i]:.0f} %" for i in o
                )
            )
        print(
            f"   {k:>6g} | {bm['frequency_hz']:6.1f} | {z:5.2f} | {poles} | "
            f"{f[np.argmax(re)]:.0f}, {band.min():.0f}-{band.max():.0f} | {tops[0]} / {tops[1]}"
        )
    print(
        "   -> the bench's oil films (Petroff x 57.8) damp the ring's mode on the belt to "
        "zeta 1.4 / 0.8 at 300 / 1000 N m/rad (overdamped below ~700): a band, not a peak, "
        "a decade wide.  The firing order 4 (33 / 50 Hz), far below the mode, makes most "
        "of the load at both speeds: no harmonic meets a resonance, and none is needed."
    )
    print()


def phaser_swing(p, rpm):
    """The phaser's (sun - ring) swing on the ripple [crank deg]: (min, max) about its
    mean, the linear model's harmonics summed over one camshaft turn."""
    from evvt_mj.physics.gearset import gear_set_matrices
    from evvt_mj.physics.ripple import cam_harmonics, motor_impedance

    gs = gear_set_matrices(p)
    M, D, S, b, cr, r = (gs[x] for x in ("M", "D", "S", "sun", "carrier", "ring"))
    m, c = cam_harmonics(p)
    w0 = rpm * math.pi / 60
    th = np.linspace(0, 2 * math.pi, 2048, endpoint=False)  # camshaft angle [rad]
    out = np.zeros_like(th)
    for o, tm, z in zip(m, c, motor_impedance(p, m * w0)):
        s = 1j * o * w0
        Z = s * M + D + S / s
        Z[cr, cr] += z
        x = np.linalg.solve(Z, -b * tm) / s  # angles of the harmonic
        out += np.real(2 * (180 / math.pi) * p.gears.k * (x[cr] - x[r]) * np.exp(1j * o * th))
    return float(out.min()), float(out.max())


# -- 2. the governed plant's poles and the 5 ms loops' margins ------------------------
def governed_plant(p):
    """u [rad/s of carrier command] and T [N m cam torque on the sun] -> timing [crank
    deg], carrier speed, sun speed: the gear set (drivetrain.gear_set_matrices) with the
    back-EMF on the carrier, closed by the governor (35) (analytic.governor)."""
    import control as ct

    from evvt_mj.physics.analytic import governor
    from evvt_mj.physics.gearset import gear_set_matrices

    gs = gear_set_matrices(p)
    M, D, S, b = gs["M"], gs["D"].copy(), gs["S"], gs["sun"]
    n, c, dr = len(b), gs["carrier"], gs["drive"]
    K, R = p.motor.torque_constant, p.motor.resistance
    D[c, c] += K * K / R  # the back-EMF (voltage held)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ S, -Mi @ D]])
    ec = np.eye(n)[c]
    B = np.vstack([np.zeros((n, 2)), Mi @ np.column_stack([ec, -b])])
    timing = 2.0 * np.degrees(b - np.eye(n)[dr])  # sun - drive, cam rad -> crank deg
    C = np.vstack(
        [
            np.concatenate([timing, np.zeros(n)]),
            np.concatenate([np.zeros(n), ec]),
            np.concatenate([np.zeros(n), b]),
        ]
    )
    mech = ct.ss(A, B, C, np.zeros((3, 2)), inputs=["tau", "T"], outputs=["phi", "wc", "ws"])
    gov = ct.tf(governor(p) * (K / R), inputs="e", outputs="tau")
    err = ct.summing_junction(inputs=["u", "-wc"], output="e")
    return ct.interconnect([mech, gov, err], inplist=["u", "T"], outlist=["phi", "wc", "ws"])


def loops(ks):
    import control as ct

    from controllers import BENCH_OCC_DEN, BENCH_OCC_NUM, BENCH_P_KP, DEG_S_PER_BENCH_UNIT
    from controllers.linear import DiscreteTF
    from evvt_mj.analysis.lti import frequency_response
    from evvt_mj.physics.analytic import plant

    T = 5e-3
    print("2. The governor and the outer loops with the belt in the plant (linearised)")
    rigid = governed_plant(_params(None))
    w = np.logspace(0, 2, 5)
    g40 = frequency_response(plant(_params(None)), w)
    gr = frequency_response(rigid[0, 0], w) * math.pi / 180
    print(
        f"   check: the rigid model's u -> phase against eq. (40) over 1-100 rad/s: "
        f"|ratio - 1| <= {np.max(np.abs(gr / g40 - 1)):.1e}"
    )
    occ = DiscreteTF.from_coefficients(
        BENCH_OCC_NUM, BENCH_OCC_DEN, period_s=T, method="tustin", gain=DEG_S_PER_BENCH_UNIT
    )
    ctrl = {
        "P (60)": ct.tf([BENCH_P_KP * DEG_S_PER_BENCH_UNIT], [1], T),
        "OCC (59)": occ.discrete * DEG_S_PER_BENCH_UNIT,
    }
    print(
        "   belt | governed-plant poles [rad/s] (the belt's and the drive servo's; the "
        "governor's pair) | "
        + " | ".join(
            f"{c}: GM [dB] at [rad/s], PM [deg] at [rad/s], max |closed-loop pole|" for c in ctrl
        )
    )
    wgrid = np.logspace(-2, math.log10(math.pi / T) - 1e-9, 2000)
    for k in ks:
        sys = governed_plant(_params(k))
        poles = np.sort_complex(sys.poles())
        fast = [q for q in poles if abs(q) > 100]
        slow = [q for q in poles if 1 < abs(q) < 100]
        # u [deg/s] -> crank deg, the free rotation's pole-zero pair at 0 cancelled
        G = ct.minreal(ct.tf(sys[0, 0]), tol=1e-6, verbose=False) * (math.pi / 180)
        g = ct.c2d(G, T, "zoh")
        cells = []
        for c in ctrl.values():
            L = c * g
            gm, pm, _, wpc, wgc, _ = ct.stability_margins(ct.frd(L, wgrid))
            cl = ct.feedback(L, 1).poles()
            cells.append(
                f"{20 * math.log10(gm):.2f} at {wpc:.2f}, {pm:.2f} at {wgc:.2f}, "
                f"{np.max(np.abs(cl)):.4f}"
            )
        fmt = lambda qs: ", ".join(
            f"{q.real:.0f}{q.imag:+.0f}j" if abs(q.imag) > 1e-6 else f"{q.real:.0f}" for q in qs
        )
        print(f"   {_name(k):>6} | {fmt(fast)}; {fmt(slow)} | " + " | ".join(cells))
    print(
        "   (the loop: the plant sampled with a zero-order hold at the controller's 5 ms, the "
        "sensor ideal)"
    )
    print(
        "   -> every pole in the left half plane; the belt's poles sit at 400-6000 rad/s, "
        "beyond the 5 ms loop's Nyquist (628 rad/s) and two decades above its crossovers; "
        "the P and OCC margins move by less than 0.5 dB / 0.4 deg with the belt: neither the "
        "governor nor the outer loop destabilises the belt mode."
    )
    print()


# -- 3. the ripple's mean load: formula against the simulation ------------------------
def measure_hold(p, rpm, settle_s=1.5, turns=3):
    """Governor holding speed (command = ring speed, no outer loop), phase from 20 crank
    deg: the time mean of the applied cam torque minus T_f over ``turns`` camshaft turns
    after ``settle_s`` [N m], the mean motor voltage [V], the phaser at the end."""
    from evvt_mj.sim.simulator import Simulator

    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=rpm)
    sim.run(settle_s, command_deg_s=sim.ring_speed_deg_s(), period_s=5e-3)
    n = int(round(turns * 120.0 / rpm / sim.model.opt.timestep))
    T, V = np.empty(n), np.empty(n)
    with sim.installed():
        for i in range(n):
            T[i] = sim.cam_torque()  # the torque of the coming step
            sim.step(1)
            V[i] = sim.motor_voltage()
    return T.mean() - p.cam.friction_torque, V.mean(), sim.phaser_deg()


def damper_shares(p, rpm):
    """Shares of the ripple's dissipated power (the formula's harmonics): the sun-ring oil
    film, the other films, the belt's damper, the motor (governor + bearing), the drive's
    servo; and their sum against sum |T_m|^2/2 Re Y (a check)."""
    from evvt_mj.physics.gearset import gear_set_damping_matrix, gear_set_matrices
    from evvt_mj.physics.oil import gear_set_damping
    from evvt_mj.physics.ripple import cam_harmonics, motor_impedance, sun_mobility

    gs = gear_set_matrices(p)
    M, D, S, b, c, r, dr = (gs[x] for x in ("M", "D", "S", "sun", "carrier", "ring", "drive"))
    D2 = gear_set_damping_matrix(p)
    m, tm = cam_harmonics(p)
    a = np.abs(tm)
    w0 = rpm * math.pi / 60
    k, B = p.gears.k, p.motor.damping
    bsr = gear_set_damping(p.oil)["sun_ring"]
    tot = {"sun-ring film": 0.0, "other films": 0.0, "belt damper": 0.0, "motor": 0.0, "servo": 0.0}
    for o, amp, z in zip(m, a, motor_impedance(p, m * w0)):
        s = 1j * o * w0
        Z = s * M + D + S / s
        Z[c, c] += z
        v = np.linalg.solve(Z, -b * amp)  # the harmonic's speeds (load -T)
        vrc = v[[r, c]]
        sr = 0.5 * bsr * (k * abs(v[c] - v[r])) ** 2
        tot["sun-ring film"] += sr
        tot["other films"] += (
            0.5 * float(np.real(np.conj(vrc) @ D2 @ vrc)) - 0.5 * B * abs(v[c]) ** 2 - sr
        )
        tot["motor"] += 0.5 * (z.real + B) * abs(v[c]) ** 2
        tot["servo"] += 0.5 * p.engine.ring_servo_gain * abs(v[dr]) ** 2
        if not p.belt.rigid:
            tot["belt damper"] += 0.5 * p.belt.damping * abs(v[r] - v[dr]) ** 2
    s = sum(tot.values())
    check = s / float(np.sum(0.5 * a * a * sun_mobility(p, m * w0).real))
    return {n: x / s for n, x in tot.items()}, check


def ripple_load_check(cases):
    from evvt_mj.physics.ripple import ripple_hold

    print(
        "3. The cam ripple's mean load: (1/w0) sum |T_m|^2/2 Re Y(j m w0) "
        "(drivetrain.ripple_load) against MuJoCo"
    )
    print(
        "   (governor holding speed, no outer loop; the time mean of the applied cam torque "
        "minus the friction T_f over 3 camshaft turns after 1.5 s; a raised voltage limit "
        "where the real one would not hold)"
    )
    print(
        "   belt | rpm | limit [V] | load formula [N m] | load MuJoCo | MuJoCo/formula "
        "| hold voltage formula / MuJoCo mean [V] | phaser at the end [crank deg]"
    )
    out = []
    for k, rpm, vlim in cases:
        p = _params(k) if vlim is None else _params(k, motor__voltage_limit=vlim)
        h = ripple_hold(p, rpm)
        dT, V, ph = measure_hold(p, rpm)
        out.append((k, rpm, dT / h["ripple_load_nm"]))
        print(
            f"   {_name(k):>6} | {rpm} | {h['limit_v']:.3f} | {h['ripple_load_nm']:.4f} | "
            f"{dT:.4f} | {dT / h['ripple_load_nm']:.3f} | {h['hold_voltage_v']:.4f} / {V:.4f} "
            f"| {ph:.2f}"
        )
    print(
        "   Where the dissipated power goes (the formula's harmonics), and the phaser's swing on "
        "the ripple (sun - ring, linear model) [crank deg]:"
    )
    for k in (None, 300.0, 1000.0, 3000.0):
        for rpm in (1000, 1500):
            sh, chk = damper_shares(_params(k), rpm)
            lo, hi = phaser_swing(_params(k), rpm)
            print(
                f"   {_name(k):>6} {rpm} rpm: "
                + ", ".join(f"{n} {100 * x:.0f} %" for n, x in sh.items())
                + f" (sum / Re Y sum - 1: {chk - 1:.0e}); phaser swing {lo:+.1f} .. {hi:+.1f}"
            )
    print(
        "   -> the formula is the simulation's mean load to 0.1-2 % from 1000 N m/rad up "
        "(second order in the ripple: behind 300 N m/rad, where the sun swings by degrees "
        "on the ripple, MuJoCo's load is 0.76 of it).  The sun-ring oil film takes most of "
        "the power: behind the belt the ring (and the sun) swing on the ripple while the "
        "carrier, on the motor's 0.12 kg m^2, stands still."
    )
    print()
    return out


def headroom_table(ks):
    from evvt_mj.physics.ripple import ripple_hold

    print(
        "   The voltage that holds the phase against T_f + the ripple's load vs the drive's "
        "limit (drivetrain.ripple_hold; R/K k = "
        f"{_params(None).motor.resistance / _params(None).motor.torque_constant * 3:.3f} V per N m):"
    )
    print(
        "   belt | 1000 rpm: load [N m], hold V, headroom [mV] | 1500 rpm: load, hold V, headroom [mV]"
    )
    for k in ks:
        p = _params(k)
        cells = []
        for rpm in (1000, 1500):
            h = ripple_hold(p, rpm)
            cells.append(
                f"{h['ripple_load_nm']:.4f}, {h['hold_voltage_v']:.4f}, {1e3 * h['headroom_v']:+.1f}"
            )
        print(f"   {_name(k):>6} | " + " | ".join(cells))
    h = ripple_hold(_params(None), 1500)
    print(
        f"   -> the load is about the same at both speeds; the headroom is not: the bench "
        f"drive's limit {h['limit_v']:.4f} V is {1e3 * (h['limit_v'] - h['friction_hold_voltage_v']):.1f} mV "
        f"above the friction's hold voltage at 1500 rpm (its fit, presets.bench) and "
        f"{1e3 * ripple_hold(_params(None), 1000)['headroom_v']:.0f} mV at 1000 rpm."
    )
    print()


# -- 4. open loop at the real limit -------------------------------------------------------
def open_loop(cases, duration_s=3.0):
    from evvt_mj.sim.health import SimulationError
    from evvt_mj.sim.simulator import Simulator

    print(
        f"4. Open loop: the governor alone holding speed (no outer controller) for "
        f"{duration_s:g} s, real voltage limit"
    )
    print(
        "   belt | rpm | time at the voltage limit [%] | at the retard stop [%] | phaser "
        "min / end [crank deg] | first at the stop [s]"
    )
    for k, rpm in cases:
        p = _params(k)
        sim = Simulator(p)
        sim.reset(phase_deg=20.0, rpm=rpm)
        wr, seen = sim.ring_speed_deg_s(), []

        def hold(t, s, wr=wr, seen=seen):  # constant command; log the phaser
            seen.append((t, s.phaser_deg()))
            return wr

        try:
            tr = sim.run(duration_s, command_deg_s=hold, period_s=5e-3)
        except SimulationError as e:
            print(f"   {_name(k):>6} | {rpm} | FAILED: {' '.join(str(e).split())[:120]}")
            continue
        h = tr.meta["health"]
        at = [t for t, ph in seen if ph <= 0.01]
        print(
            f"   {_name(k):>6} | {rpm} | {100 * h['at_voltage_limit_share']:.1f} | "
            f"{100 * h['at_retard_stop_share']:.1f} | {min(ph for _, ph in seen):.2f} / "
            f"{sim.phaser_deg():.2f} | " + (f"{at[0]:.2f}" if at else "-")
        )
    print(
        "   -> with no outer controller at all the governor loses the phase to the retard "
        "stop at 1500 rpm behind the soft belts (the motor at its limit), and holds at "
        "1000 rpm (it only slips while its integral catches up with the new load)."
    )
    print()


# -- 5. thresholds --------------------------------------------------------------------------
def thresholds(sim_ks_1500, sim_ks_1000, controllers=("P", "OCC")):
    from scipy.optimize import brentq

    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.sim.health import SimulationError
    from evvt_mj.studies.benchstudy import sine_response

    print("5. Stiffness thresholds (belt damping ratio 0.05)")
    f = lambda lk: ripple_hold(_params(10**lk), 1500)["headroom_v"]
    k15 = 10 ** brentq(f, 2.0, 4.0)
    lo = min(ripple_hold(_params(k), 1000)["headroom_v"] for k in np.logspace(0, 4, 41))
    print(
        f"   formula, hold (headroom 0): at 1500 rpm below k* = {k15:.0f} N m/rad; at 1000 rpm "
        f"none: the least headroom over 1-10000 N m/rad is {1e3 * lo:.0f} mV (the load saturates "
        f"at ~2.1 N m as k -> 0: the films then take T^2/(2c))"
    )
    print(
        "   MuJoCo, Table 6 at 1 Hz: magnitude (paper's, time at the voltage limit [%], at the stops [%])"
    )
    for rpm, ks in ((1500, sim_ks_1500), (1000, sim_ks_1000)):
        for k in ks:
            cells = []
            for c in controllers:
                try:
                    r = sine_response(c, rpm, 1.0, params=_params(k), with_health=True)
                except SimulationError as e:
                    cells.append(f"{c}: FAILED ({' '.join(str(e).split())[:60]})")
                    continue
                h = r["health"]
                cells.append(
                    f"{c} {r['mag']:.3f} ({100 * h['at_voltage_limit_share']:.0f}, "
                    f"{100 * (h['at_retard_stop_share'] + h['at_advance_stop_share']):.0f})"
                )
            lo, hi = phaser_swing(_params(k), rpm)
            print(
                f"   {rpm} rpm, belt {_name(k):>6}: "
                + "; ".join(cells)
                + f"; phaser swing on the ripple {lo:+.1f} .. {hi:+.1f} crank deg",
                flush=True,
            )
    from evvt_mj.physics.belt import static_twist

    print(
        "   At 1000 rpm a second limit: the phaser's own swing on the ripple.  Table 6's "
        "sinusoid takes the timing down to 10 crank deg, the phaser to 10 - 2 x the belt's "
        "static twist (2 x deg of (nr/ns) T_f / k) + the swing's low end:"
    )
    for k in sim_ks_1000:
        p = _params(k)
        lo, _ = phaser_swing(p, 1000)
        tw = 2 * math.degrees(static_twist(p, p.cam.friction_torque))
        print(
            f"   belt {k:>5g}: static twist {tw:.2f} crank deg, the phaser's least value "
            f"{10 - tw + lo:+.1f} crank deg (the retard stop at 0)"
        )
    print(
        "   -> at 1500 rpm the loop is lost where the hold voltage passes the limit "
        "(formula 1096 N m/rad; MuJoCo: magnitude < 0.01 at 1000, 0.14 at 1200), and "
        "degraded up to ~3000 (the sinusoid itself needs a few mV more than the hold); at "
        "1000 rpm no belt stiffness reaches the voltage limit, but below ~300 N m/rad the "
        "phaser's swing reaches the retard stop (a linear estimate past its range there) "
        "and the loop is lost to the stop instead."
    )
    print()
    return k15


# -- 6. belt damping -----------------------------------------------------------------------
def belt_damping(ks, zetas, sim_cases):
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.studies.benchstudy import sine_response

    print(
        "6. Belt damping: the 1500 rpm headroom [mV] (formula) against the belt's own "
        "damping ratio (c = 2 zeta sqrt(k J))"
    )
    print("   belt | " + " | ".join(f"zeta {z:g}" for z in zetas))
    for k in ks:
        cells = []
        for z in zetas:
            try:
                p = _params(k, zeta=z)
            except ValueError:  # a damping beyond belt.damping's bound
                cells.append("-")
                continue
            cells.append(f"{1e3 * ripple_hold(p, 1500)['headroom_v']:+.1f}")
        print(f"   {k:>6g} | " + " | ".join(cells))
    from evvt_mj.physics.belt import belt_max_timestep

    for k, z in sim_cases:
        p = _params(k, zeta=z)
        dt = min(p.solver.timestep, belt_max_timestep(p))
        p = p.replace(solver__timestep=5e-5 / math.ceil(5e-5 / dt))
        r = sine_response("P", 1500, 1.0, params=p, with_health=True)
        print(
            f"   MuJoCo, P at 1 Hz, 1500 rpm, belt {k:g} with zeta {z:g} (c = {p.belt.damping:.3g} "
            f"N m s/rad, dt {p.solver.timestep:.3g} s): magnitude {r['mag']:.3f}, at the voltage limit "
            f"{100 * r['health']['at_voltage_limit_share']:.0f} %"
        )
    print(
        "   -> no: up to zeta ~ 2 the belt's damper adds to the films' dissipation (1000 N m/rad: "
        "worse), and it cures only at c ~ 10 N m s/rad (zeta 10-20, against a belt's "
        "0.02-0.1), where it locks the ring to the crank at the ripple's frequencies "
        "(c w = 3000 N m/rad at 50 Hz): a rigid drive."
    )
    print()


# -- 7. interventions: remove the cause, the loop comes back ------------------------------
def interventions(k=300.0, rpm=1500):
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.studies.benchstudy import sine_response

    print(
        f"7. Interventions at 1500 rpm behind {k:g} N m/rad (P and OCC at 1 Hz): take the "
        "mechanism away, one piece at a time"
    )
    p = _params(k)
    h = ripple_hold(p, rpm)
    dv = h["hold_voltage_v"] - h["friction_hold_voltage_v"]
    cases = [
        ("as in the study", p),
        (
            f"voltage limit + the formula's extra hold voltage {1e3 * dv:.1f} mV",
            p.replace(motor__voltage_limit=p.motor.voltage_limit + dv),
        ),
        (
            "no cam ripple (lobes and preload 0, the friction kept)",
            p.replace(cam__lobe_amplitude=0.0, cam__preload_torque=0.0),
        ),
        ("rigid drive", _params(None)),
    ]
    for name, q in cases:
        cells = []
        for c in ("P", "OCC"):
            r = sine_response(c, rpm, 1.0, params=q, with_health=True)
            cells.append(
                f"{c} {r['mag']:.3f} (at the limit {100 * r['health']['at_voltage_limit_share']:.0f} %)"
            )
        print(f"   {name}: " + "; ".join(cells), flush=True)
    print(
        "   -> the loop comes back when the drive has the ripple load's voltage, or "
        "without the ripple: the belt matters through the mean load its swing costs."
    )
    print()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true", help="fewer simulations")
    g.add_argument(
        "--no-sim",
        action="store_true",
        help="only the formulas and the linear analysis, no MuJoCo run (seconds)",
    )
    a = ap.parse_args(argv)
    ks = (300.0, 1000.0, 3000.0, 10000.0)
    mode_and_harmonics(ks)
    loops((None,) + ks)
    if a.quick:
        ripple_load_check([(None, 1500, None), (3000.0, 1000, None)])
    elif not a.no_sim:
        ripple_load_check(
            [
                (None, 1000, None),
                (None, 1500, None),
                (300.0, 1000, None),
                (1000.0, 1000, None),
                (3000.0, 1000, None),
                (3000.0, 1500, None),
                (10000.0, 1500, None),
                (300.0, 1500, 3.0),
                (1000.0, 1500, 3.0),
            ]
        )
    headroom_table((None, 100.0, 300.0, 700.0, 1000.0, 1200.0, 1500.0, 2000.0, 3000.0, 10000.0))
    if a.no_sim:
        thresholds((), (), controllers=())
        belt_damping((300.0, 1000.0, 3000.0), (0.0, 0.05, 1.0, 10.0), ())
    elif a.quick:
        open_loop([(300.0, 1500)], duration_s=1.0)
        thresholds((1000.0, 1500.0), (), controllers=("P",))
        belt_damping((1000.0,), (0.05, 1.0, 10.0), ())
        interventions()
    else:
        open_loop(
            [
                (None, 1500),
                (300.0, 1500),
                (1000.0, 1500),
                (3000.0, 1500),
                (300.0, 1000),
                (1000.0, 1000),
            ]
        )
        thresholds((700.0, 1000.0, 1200.0, 1500.0, 2000.0, 3000.0), (30.0, 100.0, 300.0))
        belt_damping(
            (300.0, 1000.0, 3000.0),
            (0.0, 0.05, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0),
            ((1000.0, 1.0), (1000.0, 10.0), (300.0, 1.0)),
        )
        interventions()
    return 0


if __name__ == "__main__":
    sys.exit(main())
