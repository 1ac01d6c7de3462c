# evvt_mj.validate.envelope: the checks across the operating envelope.
"""``evvt validate --envelope``: the checks that hold at any operating point, at both
presets x two gear sets x three engine speeds."""

from __future__ import annotations

from ..physics import analytic
from ..sim.simulator import Simulator
from .dynamics import check_governor_loop, check_open_loop_steps, check_timestep_convergence
from .gearset import (
    JGEARS_TOL,
    check_mesh_violation,
    check_phase_integral,
    check_tooth_forces,
    check_willis,
    reflected_inertia_from_model,
)
from .rows import Row, _rel

__all__ = ["ENVELOPE_GEARS", "ENVELOPE_RPMS", "envelope_points", "envelope_checks"]


#: Gear sets of ``evvt validate --envelope``: Table 1's and one with k = 4.
ENVELOPE_GEARS = {
    "30/60/15 x3": {},
    "24/72/24 x3": dict(
        gears__sun_teeth=24, gears__ring_teeth=72, gears__planet_teeth=24, gears__n_planets=3
    ),
}
#: Engine speeds [rpm] of ``evvt validate --envelope``.
ENVELOPE_RPMS = (600.0, 1500.0, 6000.0)


def envelope_points():
    """The operating points of ``evvt validate --envelope``: (label, parameters, rpm) for
    both presets x :data:`ENVELOPE_GEARS` x :data:`ENVELOPE_RPMS`."""
    from ..params.presets import PRESETS

    for preset in ("paper", "bench"):
        for glabel, gkw in ENVELOPE_GEARS.items():
            p = PRESETS[preset](**gkw)
            for rpm in ENVELOPE_RPMS:
                yield f"{preset} {glabel} {rpm:g} rpm", p, rpm


def envelope_checks(progress=None) -> list[Row]:
    """The checks that hold at any operating point, at every point of
    :func:`envelope_points`, each row tagged with its point: Willis and planet (1), (9)
    with the cam load on, the phase integral (5) over 2 s, the open-loop steps (19)-(20),
    the governor loop T(s) and (40) against the preset's own analytic twin, the tooth
    forces (8), (10), (13)-(14), timestep convergence and mesh compliance; per gear set
    the reflected inertia (14).  (33)-(34) are the paper preset's fit targets and are
    checked by plain ``evvt validate``.  ``progress(label)`` is called before each point."""
    rows: list[Row] = []
    seen = set()
    for label, p, rpm in envelope_points():
        if progress:
            progress(label)
        out = (
            check_willis(rpms=(rpm,), cam=(True,), base=p)
            + check_phase_integral(duration=2.0, rpm=rpm, base=p)
            + check_open_loop_steps(rpm=rpm, base=p)
            + check_governor_loop(rpm=rpm, base=p)
            + check_tooth_forces(rpm=rpm, base=p)
            + check_timestep_convergence(rpm=rpm, base=p)
            + check_mesh_violation(rpm=rpm, base=p)
        )
        gears = label.rsplit(" ", 2)[0]
        if gears not in seen:
            seen.add(gears)
            sim = Simulator(p)
            jm, ja = reflected_inertia_from_model(sim), analytic.reflected_inertia(p)
            out.append(
                _rel("eq. (14) Jgears", "mass matrix vs formula", ja, jm, ja, JGEARS_TOL, "kg m^2")
            )
        for r in out:
            r.point = label
        rows += out
    return rows
