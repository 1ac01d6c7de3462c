# evvt_mj.validate.meshes: gear backlash and mesh stiffness (beyond the paper).
"""The meshes' play and stiffness against :mod:`evvt_mj.physics.meshes`.

Each run uses the paper preset at 1500 rpm with the cam profile off (a known torque on the
sun instead, :meth:`~evvt_mj.sim.simulator.Simulator.set_cam_torque_extra`) and the governor
holding or moving the carrier.  The quantity measured is the sun's offset from its
kinematic position, sigma = (th_s - th_r) - k (th_c - th_r) [cam rad]: 0 on rigid
meshes, (x_sp - x_pr) / rs with play or compliance (drivetrain module docstring), free of
the carrier's own motion.
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from ..params.presets import paper
from ..physics import meshes
from ..sim.simulator import Simulator
from .rows import Row, _rel

__all__ = [
    "sun_offset",
    "torque_reversal",
    "phase_reversal",
    "static_deflection",
    "check_backlash",
    "check_mesh_stiffness",
]


def sun_offset(sim: Simulator) -> float:
    """The sun's offset sigma from its kinematic position [cam rad] (module docstring;
    :meth:`~evvt_mj.sim.readings.Readings.play_deg` in crank degrees)."""
    return math.radians(sim.play_deg()) / 2.0


def _hold_mean(sim: Simulator, duration: float, tail: float = 0.25) -> float:
    """Run ``duration`` [s] at the current inputs; the mean of sigma over the last ``tail``
    of it [cam rad]."""
    n = sim.steps_in(duration)
    keep = max(1, int(round(tail * n)))
    acc = 0.0
    with sim.installed():
        sim.step(n - keep)
        for _ in range(keep):
            sim.step(1)
            acc += sun_offset(sim)
    return acc / keep


def torque_reversal(p: EVVTParams, torque_nm: float = 1.0, hold=0.1, rpm=1500.0) -> dict:
    """The dead zone at a torque reversal: a steady ``torque_nm`` [N m] loading the sun,
    then its reverse, each held ``hold`` [s], phase held by the governor.  Returns sigma's
    settled means before and after [cam rad] and their difference ``span``."""
    sim = Simulator(p.replace(cam__enabled=False))
    sim.reset(rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s())
    sim.set_cam_torque_extra(torque_nm)
    before = _hold_mean(sim, hold)
    sim.set_cam_torque_extra(-torque_nm)
    after = _hold_mean(sim, hold)
    return {"before": before, "after": after, "span": after - before}


def phase_reversal(p: EVVTParams, rate_deg_s: float = 5.0, hold=0.5, rpm=1500.0) -> dict:
    """The lost motion of a phase reversal: the carrier driven ``rate_deg_s`` [deg/s]
    ahead of the ring, then as far behind, each for ``hold`` [s], with no load on the sun
    but its oil films (which oppose the phase rate, so the flanks change with it).  The
    films alone bring the sun, which carries the camshaft, across the play slowly (its
    inertia over the film's damping, J_s / b about 0.36 s): ``hold`` leaves time for the
    crossing to settle, and is short enough that the phase stays clear of the stops
    (about 28 crank deg/s at 5 deg/s of carrier speed).
    Returns sigma's settled means [cam rad] and the phase [crank deg] reached at the end
    of each half, to compare with the same run on meshes without play."""
    sim = Simulator(p.replace(cam__enabled=False))
    sim.reset(phase_deg=p.gears.phasing_range_deg / 2, rpm=rpm)
    wr = sim.ring_speed_deg_s()
    sim.set_command(wr + rate_deg_s)
    before = _hold_mean(sim, hold)
    ph1 = sim.phase_deg()
    sim.set_command(wr - rate_deg_s)
    after = _hold_mean(sim, hold)
    return {
        "before": before,
        "after": after,
        "span": after - before,
        "phase_before_deg": ph1,
        "phase_after_deg": sim.phase_deg(),
    }


def static_deflection(p: EVVTParams, torque_nm: float = 1.0, hold=0.05, rpm=1500.0) -> dict:
    """Planet 0's mesh coordinates (x_sp, x_pr) [m] and sigma [cam rad] under a steady
    ``torque_nm`` [N m] loading the sun: the cam load reduced to its friction (no lobes),
    so that the reset's held state (governor preloaded, meshes deflected) is static from
    the start; means over the last quarter of ``hold`` [s]."""
    p = p.replace(cam__friction_torque=torque_nm, cam__lobe_amplitude=0.0, cam__preload_torque=0.0)
    sim = Simulator(p)
    sim.reset(rpm=rpm)
    sim.set_command(sim.ring_speed_deg_s())
    n = sim.steps_in(hold)
    keep = max(1, n // 4)
    a, b = sim.idx.mesh_tendon[0]
    xs = np.zeros(3)
    with sim.installed():
        sim.step(n - keep)
        for _ in range(keep):
            sim.step(1)
            xs += (sim.data.ten_length[a], sim.data.ten_length[b], sun_offset(sim))
    xs /= keep
    return {"x_sp": float(xs[0]), "x_pr": float(xs[1]), "sigma": float(xs[2])}


def check_backlash(backlash=1e-4, tol_dead=3e-4, tol_jump=2e-7, tol_lost=5e-3) -> list[Row]:
    """Gear backlash (``gears.backlash`` b, rigid flanks; beyond the paper): the sun's
    free play 2 b / rs (:func:`evvt_mj.physics.meshes.backlash_play`) against (a) the jump of
    sigma when a 1 N m torque on the sun reverses (the dead zone), (b) a phase reversal's
    lost motion: sigma's jump when the carrier's phase rate reverses, and the phase lost
    against the same run without play.

    Bars relative to the play: (a) 3e-4 (the flanks' near-rigid contact gives a little
    under 1 N m, as the rigid meshes' compliance); (b) sigma's jump 2e-7 (the films' load
    is tiny); the phase lost 5e-3, wider: the twins' carriers do not move alike (the
    governor sees the sun's load vanish while the play is crossed), so this one also
    holds the governor's response."""
    p0 = paper()
    p = paper(gears__backlash=backlash)
    play = meshes.backlash_play(p)
    bb = f"b = {1e3 * backlash:g} mm"
    tr = torque_reversal(p)
    pr = phase_reversal(p)
    pr0 = phase_reversal(p0)
    # the retarding half moves the phase less by the play: crank deg the play ate
    lost = (pr["phase_after_deg"] - pr["phase_before_deg"]) - (
        pr0["phase_after_deg"] - pr0["phase_before_deg"]
    )
    return [
        _rel(
            "backlash",
            f"dead zone at a 1 N m torque reversal, {bb}",
            play,
            tr["span"],
            play,
            tol_dead,
            "rad",
        ),
        _rel(
            "backlash",
            f"sun offset jump at a phase reversal, {bb}",
            play,
            pr["span"],
            play,
            tol_jump,
            "rad",
        ),
        _rel(
            "backlash",
            f"phase lost at a phase reversal against no play, {bb}",
            2.0 * math.degrees(play),
            lost,
            2.0 * math.degrees(play),
            tol_lost,
            "crank deg",
        ),
    ]


def check_mesh_stiffness(
    stiffness=1e8, damping=100.0, backlash=5e-5, dt=2.5e-6, tol=1e-8
) -> list[Row]:
    """Mesh stiffness (``gears.mesh_stiffness`` k; beyond the paper): the static
    deflection of each mesh under a steady 1 N m on the sun, x_sp = -x_pr = -(b/2 + F/k)
    with F = T / (N rs) (:func:`evvt_mj.physics.meshes.mesh_offsets`), without and with play,
    and the sun's offset (x_sp - x_pr) / rs.

    The runs step at ``dt``, within the elastic meshes' limit
    (:func:`evvt_mj.physics.meshes.mesh_max_timestep`).  With play the offset's play part
    is exact.  Bar 1e-8 relative."""
    rows = []
    for b in (0.0, backlash):
        p = paper(
            gears__mesh_stiffness=stiffness,
            gears__mesh_damping=damping,
            gears__backlash=b,
            solver__timestep=dt,
        )
        x_sp, x_pr = meshes.mesh_offsets(p, 1.0)
        sigma = (x_sp - x_pr) / p.gears.sun_radius
        got = static_deflection(p)
        kk = f"k = {stiffness:g} N/m, b = {1e3 * b:g} mm"
        rows += [
            _rel(
                "mesh stiffness",
                f"sun-planet deflection under 1 N m, {kk}",
                x_sp,
                got["x_sp"],
                x_sp,
                tol,
                "m",
            ),
            _rel(
                "mesh stiffness",
                f"planet-ring deflection under 1 N m, {kk}",
                x_pr,
                got["x_pr"],
                x_pr,
                tol,
                "m",
            ),
            _rel(
                "mesh stiffness",
                f"sun offset under 1 N m, {kk}",
                sigma,
                got["sigma"],
                sigma,
                tol,
                "rad",
            ),
        ]
    return rows
