"""The belt drive (issue 14): the gear set's (ring, carrier) mass matrix and the belt's
torsional mode (evvt_mj.drivetrain) against the compiled MuJoCo model."""
import math

import mujoco
import numpy as np
import pytest

from evvt_mj import drivetrain, paper
from evvt_mj.model import build_model


def _constrained_motions(m, d):
    """Two motions the meshes allow, (ring, carrier) = (1, 0) and (0, 1), crank still:
    the null space of the mesh equalities' Jacobian, i.e. the model's own kinematics."""
    mujoco.mj_forward(m, d)
    rows = [i for i in range(d.nefc) if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_EQUALITY]
    J = d.efc_J.reshape(d.nefc, m.nv)[rows]
    dof = {n: int(m.jnt_dofadr[m.joint(n).id]) for n in ("ring", "carrier", "crank")}
    fixed = list(dof.values())
    free = [i for i in range(m.nv) if i not in fixed]
    V = []
    for r, c in ((1.0, 0.0), (0.0, 1.0)):
        v = np.zeros(m.nv)
        v[dof["ring"]], v[dof["carrier"]] = r, c
        v[free] = np.linalg.lstsq(J[:, free], -J @ v, rcond=None)[0]
        assert np.max(np.abs(J @ v)) < 1e-12
        V.append(v)
    return np.array(V).T


@pytest.mark.parametrize("gears", [{}, {"gears__sun_teeth": 24, "gears__ring_teeth": 72,
                                        "gears__planet_teeth": 24, "gears__n_planets": 1}])
def test_ring_carrier_mass_matrix_is_the_models(gears):
    """The hand kinematics (Willis, the planet relation, the planets' orbit) give the
    same 2 x 2 mass matrix as MuJoCo's own on the constrained motions (measured: 1e-16
    relative; the belt model's ring carries no drive inertia)."""
    p = paper(belt__stiffness=2e3, **gears)
    m = build_model(p, teeth=False)
    d = mujoco.MjData(m)
    V = _constrained_motions(m, d)
    MV = np.zeros_like(V)
    for j in range(2):
        mujoco.mj_mulM(m, d, MV[:, j], V[:, j])
    got = V.T @ MV
    want = drivetrain.ring_carrier_mass_matrix(p)
    assert np.max(np.abs(got / want - 1)) < 1e-9, (got, want)


def test_rigid_drive_has_no_belt_mode():
    p = paper()
    assert drivetrain.belt_mode(p) is None and drivetrain.belt_max_timestep(p) == math.inf
    m = build_model(p, teeth=False)
    assert m.nv == 6 and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "crank") == -1


def test_belt_damping_needs_a_stiffness():
    with pytest.raises(ValueError, match=r"belt\.damping = 1\.0: .*stiffness > 0"):
        paper(belt__damping=1.0)
