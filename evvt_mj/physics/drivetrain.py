# evvt_mj.physics.drivetrain: analytic expectations of the drivetrain beyond the paper.
"""The drivetrain beyond the paper: the belt's torsional mode, the meshes' play and
stiffness, from the gear set's kinematics; the lossy gear set's quasi-static torques
(:func:`lossy_carrier_torque`, the basic-ratio method: the comment above it).

Belt
----

With a compliant belt (:class:`evvt_mj.params.BeltParams`) the crank drive, a speed
source at half crank speed, reaches the ring through a spring k and damper c.  The gear
set has two degrees of freedom, the ring and carrier angles (th_r, th_c); the others
follow from the meshes:

* sun (Willis, eq. (1)): th_s = k th_c + (1 - k) th_r, k = 1 + nr/ns;
* each planet about its pin, relative to the carrier (eq. (9)):
  th_p = rho (th_r - th_c), rho = nr/np; its absolute spin th_c + th_p;
* each planet's centre circles the sun with the carrier, at a = rs + rp (eq. (12)).

The kinetic energy gives the 2 x 2 mass matrix in (th_r, th_c)
(:func:`ring_carrier_mass_matrix`).  The belt acts on th_r alone, so with the carrier
free (its own inertia, the motor rotor's, is 400 times the ring side's) the mode is a
single inertia on the spring: omega_n^2 = k / J, J = M_rr - M_rc^2 / M_cc (the two-inertia
formula with the crank side infinitely stiff: the drive is a speed servo), mode shape
(1, -M_rc / M_cc).  Its damping ratio is zeta = c_mode / (2 J omega_n), c_mode the
dampers (belt, oil films, motor bearing, the motor's velocity gain) projected on the mode
shape, valid for light damping (the slow mode - the carrier's - is far below).

**The cam ripple's load** (:func:`ripple_load`).  The cam torque T(theta) of Fig. 5 depends
on the camshaft angle; over whole turns its work is its angle mean, the friction T_f.  When
the sun's speed ripples, w = w0 + w~, the time mean of the torque differs from T_f:
<T w> = T_f w0 exactly, so <T> = T_f - <T~ w~> / w0.  To first order w~ = -Y T~, Y(j w)
the sun's driving-point mobility (:func:`sun_mobility`, the gear set linearised about the
hold), hence

    <T> - T_f = (1 / w0) sum_m |T_m|^2 / 2 Re Y(j m W),

T_m the amplitude of the m-th harmonic per camshaft turn (W = w0): the power the dampers
take out of the ripple, paid by the drives as a mean load.  Behind a soft belt the ring
(and the sun with it) moves against the belt on the ripple while the carrier, on the
motor's inertia, stands still, so the oil films see the ripple and Re Y is large; the
carrier carries k times the extra load at the hold (eqs. (8)-(11)), i.e. (R/K) k <T>
more voltage (:func:`ripple_hold`).
"""
from __future__ import annotations

import math

import numpy as np

from .oil import gear_set_damping
from ..params.groups import EVVTParams

__all__ = ["ring_carrier_mass_matrix", "gear_set_damping_matrix", "belt_mode", "belt_max_timestep",
           "static_twist", "gear_set_matrices", "motor_impedance", "sun_mobility",
           "cam_harmonics", "ripple_load", "ripple_hold",
           "backlash_play", "mesh_offsets", "gear_set_mass_matrix", "mesh_directions",
           "mesh_fastest_mode", "mesh_max_timestep", "train_efficiency", "sun_drives", "lossy_carrier_torque",
           "lossy_ring_torque", "mesh_loss_power"]


def ring_carrier_mass_matrix(p: EVVTParams, ring_drive: bool = False) -> np.ndarray:
    """Mass matrix of the gear set in (ring angle, carrier angle) [kg m^2]:
    :func:`gear_set_mass_matrix` on the two motions the rigid meshes allow (module
    docstring: sun k th_c + (1 - k) th_r, each planet rho (th_r - th_c)), V^T M V.
    Written out,

    M_rr = Jr + (1 - k)^2 Js + N rho^2 Jp,
    M_rc = k (1 - k) Js + N rho (1 - rho) Jp,
    M_cc = Jrotor + Jc + k^2 Js + N [(1 - rho)^2 Jp + mp a^2]  (= J of eq. (16)),

    Jr, Jc, Js, Jp the bodies' polar inertias, mp a planet's mass.  ``ring_drive``: add the
    drive's inertia ``engine.ring_armature`` to the ring (the rigid drive's model)."""
    g = p.gears
    k, rho = g.k, g.ring_teeth / g.planet_teeth
    V = np.zeros((3 + g.n_planets, 2))      # (ring, carrier, sun, planets) per (th_r, th_c)
    V[0, 0], V[1, 1], V[2] = 1.0, 1.0, (1.0 - k, k)
    V[3:] = (rho, -rho)
    return V.T @ gear_set_mass_matrix(p, ring_drive) @ V


def gear_set_damping_matrix(p: EVVTParams) -> np.ndarray:
    """The gear set's dampers in (ring angle, carrier angle) [N m s/rad]: each damps its
    own relative speed (sun-ring film: sun - ring = k (th_c - th_r); carrier-ring film:
    th_c - th_r; pin films: th_p = rho (th_r - th_c); the motor bearing on th_c)."""
    g = p.gears
    b = gear_set_damping(p.oil)
    rho = g.ring_teeth / g.planet_teeth
    D = np.zeros((2, 2))
    for c, v in ((b["sun_ring"], (-g.k, g.k)), (b["carrier_ring"], (-1.0, 1.0)),
                 (g.n_planets * b["pin"], (rho, -rho)), (p.motor.damping, (0.0, 1.0))):
        D += c * np.outer(v, v)
    return D


def _motor_gain(p: EVVTParams) -> float:
    """The motor's velocity feedback on th_c [N m s/rad]: the back-EMF K^2/R with the
    governor off, the governor's velocity gain kdm with it on."""
    from .governor import motor_controller
    mo = p.motor
    return (motor_controller(p).explicit_gain if p.governor.enabled
            else mo.torque_constant ** 2 / mo.resistance)


def _mode_damping(p: EVVTParams, shape) -> float:
    """Dampers projected on a (ring, carrier) motion [N m s/rad]: the belt's on the ring
    (against the crank drive, which stands still on the mode), the gear set's
    (:func:`gear_set_damping_matrix`) and the motor's velocity feedback on th_c."""
    r, c = shape
    v = np.array([r, c])
    return p.belt.damping * r * r + float(v @ gear_set_damping_matrix(p) @ v) + _motor_gain(p) * c * c


def belt_mode(p: EVVTParams) -> dict:
    """The ring's torsional mode on the belt.

    Returns
    -------
    dict
        ``omega_rad_s`` undamped natural frequency omega_n [rad/s], ``frequency_hz``,
        ``zeta`` damping ratio [-], ``inertia_kg_m2`` the modal inertia J [kg m^2],
        ``shape`` (ring, carrier) [-]; None for a rigid drive.
    """
    if p.belt.rigid:
        return None
    M = ring_carrier_mass_matrix(p)
    shape = (1.0, float(-M[0, 1] / M[1, 1]))
    J = float(M[0, 0] - M[0, 1] ** 2 / M[1, 1])
    w = math.sqrt(p.belt.stiffness / J)
    return {"omega_rad_s": w, "frequency_hz": w / (2 * math.pi),
            "zeta": float(_mode_damping(p, shape) / (2 * J * w)), "inertia_kg_m2": J, "shape": shape}


def belt_max_timestep(p: EVVTParams) -> float:
    """Largest physics step [s] for the belt's mode: omega_n dt <= 0.5 and, for its
    damping, 2 zeta omega_n dt <= 0.5.  The belt's spring and damper are explicit in
    MuJoCo's leapfrog (the damper on the extrapolated speed, evvt_mj.physics.governor), stable
    for omega dt < 2; at 0.5 the mode's frequency is 1 % high, (omega dt)^2 / 24.
    Infinite for a rigid drive."""
    m = belt_mode(p)
    if m is None:
        return math.inf
    return 0.5 / max(m["omega_rad_s"], 2.0 * m["zeta"] * m["omega_rad_s"])


def static_twist(p: EVVTParams, sun_torque_nm: float) -> float:
    """The belt's static twist [cam rad, ring ahead of the crank drive] under a steady
    torque ``sun_torque_nm`` [N m] loading the sun: the ring carries (nr/ns) T (eqs.
    (8)-(11) at rest), which the belt holds as k x.  0 for a rigid drive."""
    if p.belt.rigid:
        return 0.0
    return p.gears.ring_teeth / p.gears.sun_teeth * sun_torque_nm / p.belt.stiffness


def gear_set_matrices(p: EVVTParams) -> dict:
    """The gear set linearised about a held phase, without the motor's drive:
    M q'' + D q' + S q = generalised forces.

    Degrees of freedom (crank drive, ring, carrier) behind a belt, (ring, carrier) for
    the rigid drive; the sun th_s = k th_c + (1 - k) th_r (Willis, eq. (1)).  M from
    :func:`ring_carrier_mass_matrix` (the rigid ring with the drive's inertia
    ``engine.ring_armature``, behind a belt the crank with it), the drive's velocity
    servo ``engine.ring_servo_gain`` a damper to ground, the belt's spring and damper
    between the ring and the crank, :func:`gear_set_damping_matrix` on (ring, carrier);
    the meshes rigid and without play (``gears.mesh_kind`` "rigid"; elastic meshes and
    backlash are not in it).

    Returns
    -------
    dict
        ``M`` [kg m^2], ``D`` [N m s/rad], ``S`` [N m/rad] (n x n), ``sun`` dth_s/dq [-],
        ``drive``, ``ring``, ``carrier`` the indices of those angles.
    """
    g, eng, be = p.gears, p.engine, p.belt
    M2 = ring_carrier_mass_matrix(p, ring_drive=be.rigid)
    D2 = gear_set_damping_matrix(p)
    if be.rigid:
        M, D, S = M2, D2.copy(), np.zeros((2, 2))
        D[0, 0] += eng.ring_servo_gain
        return {"M": M, "D": D, "S": S, "sun": np.array([1.0 - g.k, g.k]),
                "drive": 0, "ring": 0, "carrier": 1}
    M, D, S = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    M[0, 0], M[1:, 1:] = eng.ring_armature, M2
    D[1:, 1:] = D2
    D[0, 0] += eng.ring_servo_gain
    v = np.array([-1.0, 1.0, 0.0])                  # belt = ring - crank
    D += be.damping * np.outer(v, v)
    S += be.stiffness * np.outer(v, v)
    return {"M": M, "D": D, "S": S, "sun": np.array([0.0, 1.0 - g.k, g.k]),
            "drive": 0, "ring": 1, "carrier": 2}


def motor_impedance(p: EVVTParams, omega_rad_s) -> np.ndarray:
    """The motor's torque on the carrier per carrier speed at a held command
    [N m s/rad, complex], -(torque) / wc: (K/R)(Kmotor(j w) + K) with the governor (35)
    (Lm = 0), K^2/R with the governor off (a held voltage)."""
    from .analytic import governor
    from ..analysis.lti import frequency_response
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    K, R = p.motor.torque_constant, p.motor.resistance
    if p.governor.enabled:
        return K / R * (frequency_response(governor(p), w) + K)
    return np.full(w.shape, K * K / R, dtype=complex)


def sun_mobility(p: EVVTParams, omega_rad_s) -> np.ndarray:
    """The sun's driving-point mobility Y(j w) [rad/s per N m]: sun speed per torque
    applied to the sun, of the gear set linearised about a held phase
    (:func:`gear_set_matrices`) with the motor at the carrier
    (:func:`motor_impedance`): Z(s) = s M + D + S / s + z e_c e_c^T, Y = b^T Z^-1 b,
    b = dth_s/dq."""
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    gs = gear_set_matrices(p)
    M, D, S, b, c = gs["M"], gs["D"], gs["S"], gs["sun"], gs["carrier"]
    out = np.empty(w.shape, dtype=complex)
    for i, (wi, z) in enumerate(zip(w, motor_impedance(p, w))):
        s = 1j * wi
        Z = s * M + D + S / s
        Z[c, c] += z
        out[i] = b @ np.linalg.solve(Z, b)
    return out


def cam_harmonics(p: EVVTParams, samples: int = 4096):
    """Harmonics of Fig. 5's cam torque per camshaft turn: orders m [-] and complex
    amplitudes T_m [N m], T(x) = T_f + Re sum_m T_m exp(i m 2 pi x / 720) at camshaft
    angles x [crank deg] (the phase shifts x, it does not change |T_m|); of the profile
    averaged over ``samples`` equal bins of one turn (each bin its exact mean,
    :func:`evvt_mj.physics.camtorque.cam_torque_mean`); only the orders present (4 cylinders:
    multiples of 4)."""
    from .camtorque import cam_torque_mean
    if not p.cam.enabled:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=complex)
    width = 720.0 / samples                              # crank deg per bin
    t = cam_torque_mean(np.arange(samples) * width, width, p.cam)
    c = 2.0 * np.fft.rfft(t)[1:samples // 2] / samples
    m = np.arange(1, samples // 2)
    keep = np.abs(c) > 1e-9 * np.abs(c).max()
    return m[keep], c[keep]


def ripple_load(p: EVVTParams, rpm: float, samples: int = 4096) -> float:
    """The cam ripple's mean load [N m on the sun] beyond the friction T_f at a held
    phase and ``rpm``: (1 / w0) sum_m |T_m|^2 / 2 Re Y(j m w0) (module docstring;
    :func:`cam_harmonics`, :func:`sun_mobility`), w0 = the camshaft speed [rad/s].
    Second order in the ripple, valid while the motion stays linear (the phase clear of
    the stops, the motor below its voltage limit)."""
    m, c = cam_harmonics(p, samples)
    if len(m) == 0:
        return 0.0
    w0 = rpm * math.pi / 60.0
    return float(np.sum(0.5 * np.abs(c) ** 2 * sun_mobility(p, m * w0).real) / w0)


def ripple_hold(p: EVVTParams, rpm: float, samples: int = 4096) -> dict:
    """Can the motor hold the phase at ``rpm`` against the cam torque's mean *and* its
    ripple's load (:func:`ripple_load`)?

    Returns
    -------
    dict
        ``ripple_load_nm`` [N m on the sun], ``hold_voltage_v`` the voltage that holds
        against T_f + that load [V] (:func:`evvt_mj.physics.governor.hold_voltage`, the carrier
        carrying k times it), ``friction_hold_voltage_v`` against T_f alone [V],
        ``limit_v`` the drive's limit at ``rpm`` [V] and ``headroom_v`` = limit - hold
        voltage [V]: below 0 the motor cannot hold the phase, which slides to the
        retard stop.
    """
    from .governor import hold_voltage
    w0 = rpm * math.pi / 60.0
    tf = p.cam.friction_torque if p.cam.enabled else 0.0
    dt = ripple_load(p, rpm, samples)
    v = hold_voltage(p, w0, tf + dt)
    lim = p.motor.drive_voltage_limit(w0)
    return {"ripple_load_nm": dt, "hold_voltage_v": v,
            "friction_hold_voltage_v": hold_voltage(p, w0, tf), "limit_v": lim,
            "headroom_v": lim - v}


def backlash_play(p: EVVTParams) -> float:
    """The sun's free play against the carrier and ring [cam rad]: 2 b / rs, the two
    meshes in series each contributing b / rs (module docstring).  0 without backlash."""
    return 2.0 * p.gears.backlash / p.gears.sun_radius


def mesh_offsets(p: EVVTParams, sun_torque_nm: float) -> tuple:
    """Static mesh coordinates (x_sp, x_pr) [m] under a steady torque ``sun_torque_nm``
    [N m] loading the sun (positive: a load against the sun's forward rotation, as the cam
    friction): the flanks at the loaded side of the play and each mesh deflected by the
    tooth force F = T / (N rs) over its stiffness (0 for a rigid mesh):
    x_sp = -(b/2 + F/k) sign(T), x_pr = -x_sp.  (0, 0) with no load."""
    g = p.gears
    if sun_torque_nm == 0.0:
        return 0.0, 0.0
    f = abs(sun_torque_nm) / (g.n_planets * g.sun_radius)
    x = 0.5 * g.backlash + (f / g.mesh_stiffness if g.mesh_stiffness > 0 else 0.0)
    x = math.copysign(x, sun_torque_nm)
    return -x, x


def mesh_directions(p: EVVTParams) -> list:
    """The meshes' directions in the gear set's joint coordinates (ring, carrier, sun,
    planet_0 .. planet_N-1): one row c per mesh, x = c . q [m], in the model's order
    (sun_planet_0, planet_ring_0, sun_planet_1, ...)."""
    g = p.gears
    n = 3 + g.n_planets
    rows = []
    for i in range(g.n_planets):
        c = np.zeros(n)
        c[2], c[1], c[3 + i] = g.sun_radius, -g.sun_radius, g.planet_radius
        rows.append(c)
        c = np.zeros(n)
        c[3 + i], c[0], c[1] = g.planet_radius, -g.ring_radius, g.ring_radius
        rows.append(c)
    return rows


def gear_set_mass_matrix(p: EVVTParams, ring_drive: bool | None = None) -> np.ndarray:
    """Mass matrix [kg m^2] of the gear set in its joint coordinates (ring, carrier, sun,
    planet_0 ..), each planet's hinge relative to the carrier (its absolute spin
    th_c + th_p), its centre on the carrier at a = rs + rp.  ``ring_drive``: the ring with
    the drive's inertia ``engine.ring_armature``; default as the model has it, with it
    when the drive is rigid, alone behind a belt."""
    g = p.gears
    _, jr, _ = g.ring_mass_props
    _, jc, _ = g.carrier_mass_props
    _, js, _ = g.sun_mass_props
    mp, jp, _ = g.planet_mass_props
    n = 3 + g.n_planets
    M = np.zeros((n, n))
    drive = p.belt.rigid if ring_drive is None else ring_drive
    M[0, 0] = jr + (p.engine.ring_armature if drive else 0.0)
    M[1, 1] = p.motor.rotor_inertia + jc + g.n_planets * (jp + mp * g.centre_distance ** 2)
    M[2, 2] = js
    for i in range(g.n_planets):
        M[3 + i, 3 + i] = jp
        M[1, 3 + i] = M[3 + i, 1] = jp
    return M


def mesh_fastest_mode(p: EVVTParams) -> float | None:
    """The gear set's fastest mode on elastic meshes [rad/s]: the largest generalised
    eigenvalue's root of K = k sum c c^T (:func:`mesh_directions`) against
    :func:`gear_set_mass_matrix`; None for rigid meshes (with or without play)."""
    g = p.gears
    if g.mesh_stiffness == 0.0:
        return None
    from scipy.linalg import eigh
    S = sum(np.outer(c, c) for c in mesh_directions(p))
    return math.sqrt(float(eigh(g.mesh_stiffness * S, gear_set_mass_matrix(p),
                                eigvals_only=True)[-1]))


def mesh_max_timestep(p: EVVTParams) -> float:
    """Largest physics step [s] for elastic meshes (``gears.mesh_stiffness`` > 0): the
    gear set's fastest mode omega on the mesh springs (generalised eigenvalues of
    K = k sum c c^T against :func:`gear_set_mass_matrix`) needs omega dt <= 0.5, and the
    mesh dampers' fastest rate sigma (of C = c_m sum c c^T) sigma dt <= 0.5: both are
    explicit in MuJoCo's leapfrog (as the belt's, :func:`belt_max_timestep`).  Infinite
    for rigid meshes, with or without play (their limits are constraints, implicit)."""
    g = p.gears
    w = mesh_fastest_mode(p)
    if w is None:
        return math.inf
    from scipy.linalg import eigh
    S = sum(np.outer(c, c) for c in mesh_directions(p))
    sig = (float(eigh(g.mesh_damping * S, gear_set_mass_matrix(p), eigvals_only=True)[-1])
           if g.mesh_damping else 0.0)
    return 0.5 / max(w, sig)


# -- mesh losses (gears.mesh_efficiency, beyond the paper) -----------------------------------
# The basic-ratio method.  Seen from the carrier, the gear set is a fixed-axis train sun ->
# planets -> ring of basic ratio rho = (w_s - w_c) / (w_r - w_c) = -nr/ns (Willis, eq. (1));
# its two meshes in series transmit eta0 = eta^2 of the power that enters at the driving end
# (each mesh eta, Modelica's LossyGear).  At constant speeds (no inertia torques) the
# external torques on sun, ring and carrier, Ts, Tr, Tc [N m, positive along the rotation],
# balance, Ts + Tr + Tc = 0, and only the sun's and the ring's do work in the carrier frame:
# Ps = Ts (w_s - w_c), Pr = Tr (w_r - w_c).  When the sun drives (Ps > 0) the ring's torque
# absorbs eta0 of it, -Pr = eta0 Ps, so Tr = -eta0 rho Ts; when the ring drives (Pr > 0),
# -Ps = eta0 Pr, so Tr = -rho Ts / eta0.  Hence
#     Tr = -eta0^(+1 or -1) rho Ts = eta0^(+-1) (nr/ns) Ts,   Tc = -Ts (1 + eta0^(+-1) nr/ns),
# with +1 when the sun drives in the carrier frame.  From Willis, w_s - w_c = nr/(nr + ns)
# (w_s - w_r): the carrier-frame sun speed has the sign of the phase rate, so the sun drives
# when Ts and the phase rate have the same sign: a cam load (Ts = -Tcam < 0) drives the
# train when the phaser retards, and the motor drives it when it advances.  With eta0 = 1:
# Tc = -k Ts, the paper's k Tcam of eqs. (13)-(14).

def train_efficiency(p: EVVTParams) -> float:
    """eta0 = eta^2 [-]: the carrier-frame efficiency of the sun-planet-ring train (two
    meshes of ``gears.mesh_efficiency`` eta in series)."""
    return p.gears.mesh_efficiency ** 2


def sun_drives(sun_torque_nm: float, direction: float) -> bool:
    """Whether the sun drives the train in the carrier frame: its external torque
    ``sun_torque_nm`` and the phase rate (of sign ``direction``: > 0 advancing, < 0
    retarding) have the same sign (carrier-frame power Ts (w_s - w_c) > 0)."""
    if direction == 0 or not math.isfinite(direction):
        raise ValueError(f"direction = {direction!r}: must be > 0 (advancing) or < 0 (retarding)")
    return sun_torque_nm * direction > 0


def lossy_ring_torque(p: EVVTParams, sun_torque_nm: float, direction: float) -> float:
    """The ring's external torque Tr = eta0^(+-1) (nr/ns) Ts [N m] that balances the sun's
    external torque ``sun_torque_nm`` (Ts, positive along the rotation; a cam load Tcam of
    eq. (8) is Ts = -Tcam) while the phase moves at a constant rate of sign ``direction``
    (> 0 advancing): exponent +1 when the sun drives in the carrier frame
    (:func:`sun_drives`), -1 when the ring drives (the derivation: the comment above)."""
    g = p.gears
    e0 = train_efficiency(p)
    f = e0 if sun_drives(sun_torque_nm, direction) else 1.0 / e0
    return f * g.ring_teeth / g.sun_teeth * sun_torque_nm


def lossy_carrier_torque(p: EVVTParams, sun_torque_nm: float, direction: float) -> float:
    """The quasi-static motor (carrier) torque Tc = -(Ts + Tr) = -Ts (1 + eta0^(+-1) nr/ns)
    [N m] that moves the phase at a constant rate of sign ``direction`` (> 0 advancing,
    < 0 retarding) against a constant external torque ``sun_torque_nm`` Ts on the sun
    (positive along the rotation; a cam load Tcam is Ts = -Tcam), inertia and dampers
    left out: Ts + Tr + Tc = 0 with Tr from :func:`lossy_ring_torque`.  Lossless
    (eta = 1) it is the paper's k Tcam (eqs. (13)-(14)); the exponent is +1 when the sun
    drives in the carrier frame (Ts and the phase rate of one sign: retarding under a cam
    load, which then needs less than k Tcam), -1 when the motor drives it (advancing against
    a cam load: more than k Tcam)."""
    return -(sun_torque_nm + lossy_ring_torque(p, sun_torque_nm, direction))


def mesh_loss_power(p: EVVTParams, sun_torque_nm: float, sun_speed_cf: float) -> float:
    """The power [W] the two meshes dissipate in the quasi-static state of
    :func:`lossy_carrier_torque`: (1 - eta0) of the carrier-frame power of the driving
    end, |Ts (w_s - w_c)| when the sun drives, |Tr (w_r - w_c)| = |Ts (w_s - w_c)| / eta0
    when the ring drives.  ``sun_speed_cf`` is the sun's speed relative to the carrier,
    w_s - w_c [rad/s] (the phase rate's sign)."""
    e0 = train_efficiency(p)
    ps = sun_torque_nm * sun_speed_cf
    return (1.0 - e0) * abs(ps) * (1.0 if ps > 0 else 1.0 / e0)
