# evvt_mj.physics.meshes: the meshes' play and stiffness.
"""The meshes' play and stiffness (beyond the paper): the sun's free play, the static
mesh offsets under a load, the meshes' directions in the joint coordinates and the
elastic meshes' fastest mode and time-step bound.

Each mesh's coordinate is x = c . q [m] of pitch arc (:func:`mesh_directions`).  With a
backlash b per mesh the sun has 2 b / rs of free play against the carrier and ring, the
two meshes in series (:func:`backlash_play`).
"""

from __future__ import annotations

import math

import numpy as np

from ..params.groups import EVVTParams
from .gearset import gear_set_mass_matrix

__all__ = [
    "backlash_play",
    "mesh_offsets",
    "mesh_directions",
    "mesh_fastest_mode",
    "mesh_max_timestep",
]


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


def mesh_fastest_mode(p: EVVTParams) -> float | None:
    """The gear set's fastest mode on elastic meshes [rad/s]: the largest generalised
    eigenvalue's root of K = k sum c c^T (:func:`mesh_directions`) against
    :func:`~evvt_mj.physics.gearset.gear_set_mass_matrix`; None for rigid meshes (with or without play)."""
    g = p.gears
    if g.mesh_stiffness == 0.0:
        return None
    from scipy.linalg import eigh

    S = sum(np.outer(c, c) for c in mesh_directions(p))
    return math.sqrt(
        float(eigh(g.mesh_stiffness * S, gear_set_mass_matrix(p), eigvals_only=True)[-1])
    )


def mesh_max_timestep(p: EVVTParams) -> float:
    """Largest physics step [s] for elastic meshes (``gears.mesh_stiffness`` > 0): the
    gear set's fastest mode omega on the mesh springs (generalised eigenvalues of
    K = k sum c c^T against :func:`~evvt_mj.physics.gearset.gear_set_mass_matrix`) needs omega dt <= 0.5, and the
    mesh dampers' fastest rate sigma (of C = c_m sum c c^T) sigma dt <= 0.5: both are
    explicit in MuJoCo's leapfrog (as the belt's,
    :func:`evvt_mj.physics.belt.belt_max_timestep`).  Infinite
    for rigid meshes, with or without play (their limits are constraints, implicit)."""
    g = p.gears
    w = mesh_fastest_mode(p)
    if w is None:
        return math.inf
    from scipy.linalg import eigh

    S = sum(np.outer(c, c) for c in mesh_directions(p))
    sig = (
        float(eigh(g.mesh_damping * S, gear_set_mass_matrix(p), eigvals_only=True)[-1])
        if g.mesh_damping
        else 0.0
    )
    return 0.5 / max(w, sig)
