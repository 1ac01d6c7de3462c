"""Why does Table 6's closed loop fail behind a soft belt at 1500 rpm and not at 1000 rpm?

The drivetrain study (``evvt reproduce drivetrain``): behind belts of 300 and
1000 N m/rad (the belt's own damping ratio 0.05) the bench loops ((60) P, (59) OCC) at
1500 rpm do not follow Table 6's sinusoids (its report gives the magnitudes and the time
at the voltage limit and the end stops), at 1000 rpm they do.  This script tests the
candidate mechanisms, each with numbers (bench preset throughout), and prints each
conclusion from the numbers it has just computed:

1. **A resonance?**  The belt mode (:func:`evvt_mj.physics.belt.belt_mode`, with the oil
   films, the governor (35) and the belt's own damping) against the cam torque's
   harmonics (4 cylinders: orders 4, 8, ... per camshaft turn).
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
   voltage, and without the cam ripple, behind 300 and 1000 N m/rad.

Usage: python scripts/belt_resonance.py [--quick | --no-sim]
(--quick: fewer simulations; --no-sim: the formulas and the linear analysis only)
Headless; prints its findings (under a minute on one core; --quick and --no-sim
seconds).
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
    from evvt_mj.params.presets import BENCH_DRAG_SCALE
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
    rpms = (1000, 1500)
    fire = {rpm: 4 * rpm / 120 for rpm in rpms}  # order 4 [Hz]
    for rpm in rpms:
        w0 = rpm * math.pi / 60
        print(
            f"   at {rpm} rpm order 4 (the firing frequency, 2 per crank turn) is at "
            f"{fire[rpm]:.1f} Hz, order m at m x {w0 / 2 / math.pi:.2f} Hz"
        )
    print(
        "   belt [N m/rad] | mode [Hz] | zeta (films+governor+belt) | poles [rad/s] "
        "| Re Y: peak, half-power band [Hz] | the ripple load's largest orders at 1000 / 1500 rpm "
        "| the load's share in the band, 1000 / 1500 rpm"
    )
    f = np.linspace(5, 3000, 2996)
    rows = []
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
        lo, hi = float(band.min()), float(band.max())
        tops, inband = [], []
        for rpm in rpms:
            w0 = rpm * math.pi / 60
            share = 0.5 * a * a * sun_mobility(p, m * w0).real
            share /= share.sum()
            fm = m * w0 / 2 / math.pi
            inband.append(float(share[(fm >= lo) & (fm <= hi)].sum()))
            o = np.argsort(share)[::-1][:3]
            tops.append(", ".join(f"{m[i]} ({fm[i]:.0f} Hz) {100 * share[i]:.0f} %" for i in o))
        rows.append((k, z, lo, hi, inband))
        print(
            f"   {k:>6g} | {bm['frequency_hz']:6.1f} | {z:5.2f} | {poles} | "
            f"{f[np.argmax(re)]:.0f}, {lo:.0f}-{hi:.0f} | {tops[0]} / {tops[1]} | "
            f"{100 * inband[0]:.0f} / {100 * inband[1]:.0f} %"
        )
    zs = [r[1] for r in rows]
    over = [r[0] for r in rows if r[1] >= 1.0]
    hits = [
        f"{rpm} rpm behind {k:g}"
        for k, _, lo, hi, _ in rows
        for rpm in rpms
        if lo <= fire[rpm] <= hi
    ]
    print(
        f"   -> the bench's oil films (Petroff x {BENCH_DRAG_SCALE:.1f}), the governor and the "
        "belt's own damping leave the ring's mode on the belt with zeta "
        + " / ".join(f"{z:.2f}" for z in zs)
        + " at "
        + " / ".join(f"{k:g}" for k in ks)
        + " N m/rad ("
        + (f"overdamped at {', '.join(f'{k:g}' for k in over)}" if over else "underdamped at each")
        + f").  The firing order (4: {fire[1000]:.0f} / "
        f"{fire[1500]:.0f} Hz) lies inside the mode's half-power band at "
        + (", ".join(hits) if hits else "no speed and belt here")
        + "; the harmonics inside the band make "
        + ", ".join(f"{100 * ib[0]:.0f} / {100 * ib[1]:.0f} % ({k:g})" for k, _, _, _, ib in rows)
        + " of the ripple load at 1000 / 1500 rpm."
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
    res = {}
    for k in ks:
        sys = governed_plant(_params(k))
        poles = np.sort_complex(sys.poles())
        fast = [q for q in poles if abs(q) > 100]
        slow = [q for q in poles if 1 < abs(q) < 100]
        # u [deg/s] -> crank deg, the free rotation's pole-zero pair at 0 cancelled
        G = ct.minreal(ct.tf(sys[0, 0]), tol=1e-6, verbose=False) * (math.pi / 180)
        g = ct.c2d(G, T, "zoh")
        cells, margins = [], []
        for c in ctrl.values():
            L = c * g
            gm, pm, _, wpc, wgc, _ = ct.stability_margins(ct.frd(L, wgrid))
            cl = float(np.max(np.abs(ct.feedback(L, 1).poles())))
            margins.append((20 * math.log10(gm), pm, wgc, cl))
            cells.append(f"{20 * math.log10(gm):.2f} at {wpc:.2f}, {pm:.2f} at {wgc:.2f}, {cl:.4f}")
        res[k] = {"poles": poles, "belt": [q for q in fast if abs(q.imag) > 1e-6], "m": margins}
        fmt = lambda qs: ", ".join(
            f"{q.real:.0f}{q.imag:+.0f}j" if abs(q.imag) > 1e-6 else f"{q.real:.0f}" for q in qs
        )
        print(f"   {_name(k):>6} | {fmt(fast)}; {fmt(slow)} | " + " | ".join(cells))
    print(
        "   (the loop: the plant sampled with a zero-order hold at the controller's 5 ms, the "
        "sensor ideal)"
    )
    nyq = math.pi / T
    rig = res[None]["m"] if None in res else None
    belts = [k for k in ks if k is not None]
    re_max = max(float(np.max(r["poles"].real[np.abs(r["poles"]) > 1e-9])) for r in res.values())
    z_max = max(m[3] for r in res.values() for m in r["m"])
    wc = max(m[2] for r in res.values() for m in r["m"])
    bp = [abs(q) for k in belts for q in res[k]["belt"]]
    parts = [
        f"-> the largest real part of a governed-plant pole (the free rotation's 0 aside) is "
        f"{re_max:.1f} rad/s and the largest closed-loop |z| {z_max:.4f}"
        + (": every loop stable" if re_max < 0 and z_max < 1 else ": NOT every loop is stable")
    ]
    if bp:
        below = [f"{k:g}" for k in belts if any(abs(q) < nyq for q in res[k]["belt"])]
        parts.append(
            f"the belt's poles sit at |s| = {min(bp):.0f}-{max(bp):.0f} rad/s, "
            + (
                f"below the 5 ms loop's Nyquist ({nyq:.0f} rad/s) behind {', '.join(below)} "
                "N m/rad, beyond it behind the others,"
                if below
                else f"beyond the 5 ms loop's Nyquist ({nyq:.0f} rad/s),"
            )
            + f" {min(bp) / wc:.0f}-{max(bp) / wc:.0f} times its fastest crossover "
            f"({wc:.1f} rad/s)"
        )
    if rig and belts:
        dgm = max(abs(res[k]["m"][i][0] - rig[i][0]) for k in belts for i in range(len(rig)))
        dpm = max(abs(res[k]["m"][i][1] - rig[i][1]) for k in belts for i in range(len(rig)))
        parts.append(
            f"the P and OCC margins move by at most {dgm:.2f} dB / {dpm:.2f} deg with the belt"
            + (
                ": neither the governor nor the outer loop destabilises the belt mode"
                if re_max < 0 and z_max < 1
                else ""
            )
        )
    print("   " + "; ".join(parts) + ".")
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
    shares, swings = {}, {}
    for k in (None, 300.0, 1000.0, 3000.0):
        for rpm in (1000, 1500):
            sh, chk = damper_shares(_params(k), rpm)
            lo, hi = phaser_swing(_params(k), rpm)
            shares[(k, rpm)], swings[(k, rpm)] = sh, (lo, hi)
            print(
                f"   {_name(k):>6} {rpm} rpm: "
                + ", ".join(f"{n} {100 * x:.0f} %" for n, x in sh.items())
                + f" (sum / Re Y sum - 1: {chk - 1:.0e}); phaser swing {lo:+.1f} .. {hi:+.1f}"
            )
    from evvt_mj.params.presets import BENCH_INERTIA

    good = [abs(r - 1) for k, _, r in out if k is None or k >= 1000.0]
    soft = [(k, rpm, r) for k, rpm, r in out if k is not None and k < 1000.0]
    text = "   -> "
    if good:
        text += (
            f"the formula is the simulation's mean load to within {100 * max(good):.1f} % "
            "from 1000 N m/rad up (and rigid)"
        )
    if soft:
        text += "; it is second order in the ripple: behind " + ", ".join(
            f"{k:g} N m/rad at {rpm} rpm (the phaser swinging "
            f"{swings[(k, rpm)][0]:+.0f} .. {swings[(k, rpm)][1]:+.0f} crank deg) MuJoCo's "
            f"load is {r:.2f} of it"
            for k, rpm, r in soft
            if (k, rpm) in swings
        )
    belt = [sh for (k, _), sh in shares.items() if k is not None]
    rig = [sh for (k, _), sh in shares.items() if k is None]

    def span(name, rows):
        lo, hi = (f"{f(100 * sh[name] for sh in rows):.0f}" for f in (min, max))
        return f"{lo} %" if lo == hi else f"{lo}-{hi} %"

    text += (
        f".  Behind the belts the sun-ring oil film takes {span('sun-ring film', belt)} of the "
        f"power ({span('sun-ring film', rig)} rigid), the belt's damper "
        f"{span('belt damper', belt)}, the motor {span('motor', belt)} "
        f"({span('motor', rig)} rigid): the ring and the sun swing on the ripple while the "
        f"carrier, on the motor's {BENCH_INERTIA:.2f} kg m^2, barely moves."
    )
    print(text)
    print()
    return out


def headroom_table(ks):
    from evvt_mj.physics.ripple import ripple_hold

    p0 = _params(None)
    print(
        "   The voltage that holds the phase against T_f + the ripple's load vs the drive's "
        "limit (drivetrain.ripple_hold; R/K k = "
        f"{p0.motor.resistance / p0.motor.torque_constant * p0.gears.k:.3f} V per N m):"
    )
    print(
        "   belt | 1000 rpm: load [N m], hold V, headroom [mV] | 1500 rpm: load, hold V, headroom [mV]"
    )
    ratio = []
    for k in ks:
        p = _params(k)
        cells, loads = [], []
        for rpm in (1000, 1500):
            h = ripple_hold(p, rpm)
            loads.append(h["ripple_load_nm"])
            cells.append(
                f"{h['ripple_load_nm']:.4f}, {h['hold_voltage_v']:.4f}, {1e3 * h['headroom_v']:+.1f}"
            )
        if k is not None:
            ratio.append(loads[1] / loads[0])
        print(f"   {_name(k):>6} | " + " | ".join(cells))
    h = ripple_hold(p0, 1500)
    h10 = ripple_hold(p0, 1000)
    print(
        f"   -> behind these belts the load at 1500 rpm is {min(ratio):.2f}-{max(ratio):.2f} "
        f"times that at 1000 rpm; the headroom differs far more: the bench drive's limit "
        f"{h['limit_v']:.4f} V is {1e3 * (h['limit_v'] - h['friction_hold_voltage_v']):.1f} mV "
        f"above the friction's hold voltage at 1500 rpm (its fit, presets.bench) and "
        f"{1e3 * (h10['limit_v'] - h10['friction_hold_voltage_v']):.0f} mV at 1000 rpm."
    )
    print()


# -- 4. open loop at the real limit -------------------------------------------------------
def open_loop(cases, duration_s=3.0):
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.sim.health import SimulationError
    from evvt_mj.sim.simulator import Simulator

    start = 20.0
    print(
        f"4. Open loop: the governor alone holding speed (no outer controller) for "
        f"{duration_s:g} s from {start:g} crank deg, real voltage limit"
    )
    print(
        "   belt | rpm | time at the voltage limit [%] | at the retard stop [%] | phaser "
        "min / mean over the last second [crank deg] | first at the stop [s] | hold headroom "
        "(formula) [mV] | the phaser's swing on the ripple (linear) [crank deg]"
    )
    lost, held = [], []
    for k, rpm in cases:
        p = _params(k)
        head = 1e3 * ripple_hold(p, rpm)["headroom_v"]
        lo, hi = phaser_swing(p, rpm)
        sim = Simulator(p)
        sim.reset(phase_deg=start, rpm=rpm)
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
        # the 5 ms samples fall on 4 (1500 rpm) or 6 (1000 rpm) points of each firing
        # period: their mean is the phaser's, the firing order's swing cancelled
        mean = float(np.mean([ph for t, ph in seen if t >= duration_s - 1.0]))
        (lost if at else held).append((k, rpm, head, mean + lo))
        print(
            f"   {_name(k):>6} | {rpm} | {100 * h['at_voltage_limit_share']:.1f} | "
            f"{100 * h['at_retard_stop_share']:.1f} | {min(ph for _, ph in seen):.2f} / "
            f"{mean:.2f} | " + (f"{at[0]:.2f}" if at else "-") + f" | {head:+.1f} | "
            f"{lo:+.1f} .. {hi:+.1f}"
        )

    def names(rows):
        return ", ".join(f"{_name(k)} at {rpm} rpm" for k, rpm, _, _ in rows) or "none"

    why = []
    for k, rpm, head, low in lost:
        c = []
        if head < 0:
            c.append(f"the hold needs {-head:.1f} mV more than the drive has")
        if low < 0:
            c.append(f"the swing about the phaser's mean reaches {low:+.1f} crank deg")
        why.append(f"{_name(k)} at {rpm} rpm: " + (" and ".join(c) or "neither formula says why"))
    print(
        f"   -> with no outer controller the phaser reaches the retard stop behind "
        f"{names(lost)}"
        + (f" and stays off it behind {names(held)}" if held else "")
        + (" (" + "; ".join(why) + ")" if why else "")
        + "."
    )
    print()


# -- 5. thresholds --------------------------------------------------------------------------
def _crossing(f, lo, hi, n=31):
    """The first k in [lo, hi] (log grid, then brentq) where f changes sign; None if none."""
    from scipy.optimize import brentq

    g = np.logspace(math.log10(lo), math.log10(hi), n)
    v = [f(x) for x in g]
    for a, b, fa, fb in zip(g, g[1:], v, v[1:]):
        if fa * fb <= 0:
            return 10 ** brentq(lambda lk: f(10**lk), math.log10(a), math.log10(b))
    return None


def _phaser_least_1000(k):
    """The phaser's least value on Table 6's sinusoid at 1000 rpm (linear estimate, crank
    deg): 10 - 2 x the static twist under T_f + the ripple swing's low end."""
    from evvt_mj.physics.belt import static_twist

    p = _params(k)
    return 10 - 2 * math.degrees(static_twist(p, p.cam.friction_torque)) + phaser_swing(p, 1000)[0]


def thresholds(sim_ks_1500, sim_ks_1000, controllers=("P", "OCC")):
    from evvt_mj.physics.belt import static_twist
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.sim.health import SimulationError
    from evvt_mj.studies.benchstudy import sine_response

    print("5. Stiffness thresholds (belt damping ratio 0.05)")
    k15 = _crossing(lambda k: ripple_hold(_params(k), 1500)["headroom_v"], 100.0, 1e4)
    grid = np.logspace(0, 4, 41)
    h10 = [ripple_hold(_params(k), 1000) for k in grid]
    lo = min(h["headroom_v"] for h in h10)
    i_max = int(np.argmax([h["ripple_load_nm"] for h in h10]))
    k10 = _crossing(_phaser_least_1000, 30.0, 1e4)
    print(
        "   formula, hold (headroom 0): at 1500 rpm "
        + (f"below k* = {k15:.0f} N m/rad" if k15 else "at no stiffness in 100-10000 N m/rad")
        + f"; at 1000 rpm {'none' if lo > 0 else 'below some'}: the least headroom over "
        f"1-10000 N m/rad is {1e3 * lo:.0f} mV (the load is bounded: at most "
        f"{h10[i_max]['ripple_load_nm']:.2f} N m, at {grid[i_max]:.0f} N m/rad, and "
        f"{h10[0]['ripple_load_nm']:.2f} at 1 N m/rad, where the sun swings against the films "
        "alone)"
    )
    print(
        "   MuJoCo, Table 6 at 1 Hz: magnitude (paper's, time at the voltage limit [%], at the "
        "stops [%])"
    )
    mags = {}
    for rpm, ks in ((1500, sim_ks_1500), (1000, sim_ks_1000)):
        for k in ((None,) if ks else ()) + tuple(ks):
            cells = []
            for c in controllers:
                try:
                    r = sine_response(c, rpm, 1.0, params=_params(k), with_health=True)
                except SimulationError as e:
                    cells.append(f"{c}: FAILED ({' '.join(str(e).split())[:60]})")
                    continue
                h = r["health"]
                stops = h["at_retard_stop_share"] + h["at_advance_stop_share"]
                mags[(rpm, k, c)] = (r["mag"], stops)
                cells.append(
                    f"{c} {r['mag']:.3f} ({100 * h['at_voltage_limit_share']:.0f}, "
                    f"{100 * stops:.0f})"
                )
            lo_, hi_ = phaser_swing(_params(k), rpm)
            print(
                f"   {rpm} rpm, belt {_name(k):>6}: "
                + "; ".join(cells)
                + f"; phaser swing on the ripple {lo_:+.1f} .. {hi_:+.1f} crank deg",
                flush=True,
            )
    print(
        "   At 1000 rpm a second limit: the phaser's own swing on the ripple.  Table 6's "
        "sinusoid takes the timing down to 10 crank deg, the phaser to 10 - 2 x the belt's "
        "static twist (2 x deg of (nr/ns) T_f / k) + the swing's low end:"
    )
    for k in sim_ks_1000 or (300.0, 1000.0):
        p = _params(k)
        tw = 2 * math.degrees(static_twist(p, p.cam.friction_torque))
        print(
            f"   belt {k:>5g}: static twist {tw:.2f} crank deg, the phaser's least value "
            f"{_phaser_least_1000(k):+.1f} crank deg (the retard stop at 0)"
        )

    def sim_text(rpm):
        ks = [k for k in (sim_ks_1500 if rpm == 1500 else sim_ks_1000)]
        c0 = controllers[0] if controllers else None
        if not ks or c0 is None or (rpm, None, c0) not in mags:
            return ""
        rig = mags[(rpm, None, c0)][0]
        cells = ", ".join(
            f"{mags[(rpm, k, c0)][0]:.3f} at {k:g}"
            + (
                f" ({100 * mags[(rpm, k, c0)][1]:.0f} % at the stops)"
                if mags[(rpm, k, c0)][1] >= 0.005
                else ""
            )
            for k in ks
            if (rpm, k, c0) in mags
        )
        return f" (MuJoCo, {c0}: {cells}; rigid {rig:.3f})"

    print(
        "   -> at 1500 rpm the hold voltage passes the limit "
        + (f"below k* = {k15:.0f} N m/rad" if k15 else "nowhere")
        + sim_text(1500)
        + "; at 1000 rpm "
        + ("no belt stiffness reaches the voltage limit, but " if lo > 0 else "")
        + ""
        + (
            f"below {k10:.0f} N m/rad the linear estimate of the phaser's least value is past "
            "the retard stop"
            if k10
            else "the phaser's swing reaches the retard stop at no stiffness from 30 N m/rad up"
        )
        + sim_text(1000)
        + "."
    )
    print()
    return k15


# -- 6. belt damping -----------------------------------------------------------------------
def belt_damping(ks, zetas, sim_cases):
    from evvt_mj.physics.belt import belt_max_timestep
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.studies.benchstudy import sine_response

    print(
        "6. Belt damping: the 1500 rpm headroom [mV] (formula) against the belt's own "
        "damping ratio (c = 2 zeta sqrt(k J))"
    )
    print("   belt | " + " | ".join(f"zeta {z:g}" for z in zetas))
    head = {}
    for k in ks:
        cells = []
        for z in zetas:
            try:
                p = _params(k, zeta=z)
            except ValueError:  # a damping beyond belt.damping's bound
                cells.append("-")
                continue
            head[(k, z)] = (1e3 * ripple_hold(p, 1500)["headroom_v"], p.belt.damping)
            cells.append(f"{head[(k, z)][0]:+.1f}")
        print(f"   {k:>6g} | " + " | ".join(cells))
    sims = []
    for k, z in sim_cases:
        p = _params(k, zeta=z)
        base = p.solver.timestep
        p = p.replace(solver__timestep=base / math.ceil(base / min(base, belt_max_timestep(p))))
        r = sine_response("P", 1500, 1.0, params=p, with_health=True)
        sims.append((k, z, r["mag"]))
        print(
            f"   MuJoCo, P at 1 Hz, 1500 rpm, belt {k:g} with zeta {z:g} (c = {p.belt.damping:.3g} "
            f"N m s/rad, dt {p.solver.timestep:.3g} s): magnitude {r['mag']:.3f}, at the voltage limit "
            f"{100 * r['health']['at_voltage_limit_share']:.0f} %"
        )
    w = 2 * math.pi * 4 * 1500 / 120  # the firing order at 1500 rpm [rad/s]
    parts = []
    for k in ks:
        row = [(z, *head[(k, z)]) for z in zetas if (k, z) in head]
        own = next((h for z, h, _ in row if z == 0.05), None)
        worse = [z for z, h, _ in row if own is not None and z > 0.05 and h < own]
        cure = next(((z, c) for z, h, c in row if h >= 0 and z > 0.05), None)
        t = f"{k:g} N m/rad: "
        if own is not None and own >= 0:
            t += f"holds at the belt's own zeta 0.05 ({own:+.1f} mV)"
        else:
            t += (
                "more damping first makes it worse (zeta "
                + (f"{worse[0]:g}" if len(worse) == 1 else f"{min(worse):g}-{max(worse):g}")
                + ")"
                if worse
                else "more damping helps from the start"
            )
            t += (
                f", holds from zeta {cure[0]:g} (c = {cure[1]:.1f} N m s/rad, c w = "
                f"{cure[1] * w:.0f} N m/rad at the firing frequency, {cure[1] * w / k:.1f} k)"
                if cure
                else ", holds at none of these"
            )
        parts.append(t)
    print(
        "   -> does the belt's damper cure it?  "
        + "; ".join(parts)
        + (
            ".  MuJoCo: "
            + ", ".join(f"magnitude {m:.3f} at {k:g} N m/rad, zeta {z:g}" for k, z, m in sims)
            if sims
            else ""
        )
        + ".  A belt's own zeta is 0.02-0.1: the cure is a damper whose c w exceeds the belt's "
        "stiffness at the ripple's frequencies, one that locks the ring to the crank, a rigid "
        "drive."
    )
    print()


# -- 7. interventions: remove the cause, the loop comes back ------------------------------
def interventions(ks=(300.0, 1000.0), rpm=1500):
    from evvt_mj.physics.ripple import ripple_hold
    from evvt_mj.studies.benchstudy import sine_response

    print(
        f"7. Interventions at {rpm} rpm (P and OCC at 1 Hz): take the mechanism away, one piece "
        "at a time"
    )

    def run(q):
        out = []
        for c in ("P", "OCC"):
            r = sine_response(c, rpm, 1.0, params=q, with_health=True)
            h = r["health"]
            out.append(
                (
                    c,
                    r["mag"],
                    h["at_voltage_limit_share"],
                    h["at_retard_stop_share"] + h["at_advance_stop_share"],
                )
            )
        return out

    def show(name, res):
        print(
            f"   {name}: "
            + "; ".join(
                f"{c} {m:.3f} (at the limit {100 * lim:.0f} %, at the stops {100 * st:.1f} %)"
                for c, m, lim, st in res
            ),
            flush=True,
        )

    rigid = run(_params(None))
    show("rigid drive", rigid)
    back = {}
    for k in ks:
        p = _params(k)
        h = ripple_hold(p, rpm)
        dv = h["hold_voltage_v"] - h["friction_hold_voltage_v"]
        lo, hi = phaser_swing(p, rpm)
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
        ]
        print(
            f"   behind {k:g} N m/rad (the phaser's swing on the ripple {lo:+.1f} .. {hi:+.1f} crank deg):"
        )
        for name, q in cases:
            res = run(q)
            show("  " + name, res)
            # the loop is back: each controller's magnitude within 10 % of the rigid drive's
            back[(k, name.split()[0])] = (
                all(m >= 0.9 * r[1] for (_, m, _, _), r in zip(res, rigid)),
                max(st for *_, st in res),
            )
    from evvt_mj.physics.belt import static_twist

    parts, swing = [], []
    for k in ks:
        v, vs = back[(k, "voltage")]
        n, _ = back[(k, "no")]
        parts.append(
            f"behind {k:g} N m/rad the drive's extra hold voltage "
            + ("brings the loop back" if v else "does not bring it back")
            + ", taking the ripple away "
            + ("does" if n else "does not")
        )
        if not v:
            p = _params(k)
            least = (
                10
                - 2 * math.degrees(static_twist(p, p.cam.friction_torque))
                + phaser_swing(p, rpm)[0]
            )
            swing.append(
                f"behind {k:g} N m/rad Table 6's sinusoid would take the phaser to {least:+.1f} "
                f"crank deg on the ripple (linear), and it touches the retard stop "
                f"({100 * vs:.1f} % of the time) while the loop stands still"
            )
    print(
        "   -> "
        + "; ".join(parts)
        + " (back: P and OCC within 10 % of the rigid drive's magnitude)."
        + (
            "  Where the voltage alone does not bring it back, the swing holds the loop: "
            + "; ".join(swing)
            + ".  The belt matters through the mean load its swing costs and, where the "
            "swing reaches the stop, through the swing itself."
            if swing
            else "  The belt matters through the mean load its swing costs."
        )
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
