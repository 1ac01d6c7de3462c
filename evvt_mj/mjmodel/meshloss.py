# evvt_mj.mjmodel.meshloss: the mesh losses' parts of the MuJoCo model (gears.mesh_efficiency < 1).
"""What :mod:`evvt_mj.mjmodel.build` adds for lossy meshes, and what the C callbacks take.

Each mesh loses (1 - eta) of the power it transmits, Modelica's ``LossyGear`` in the carrier
frame: the physics and the friction bound are in evvt_mj/mjmodel/csrc/losses.c (``evvt_mesh_loss()``), the
analytic expectations in :mod:`evvt_mj.physics.losses` (``lossy_carrier_torque``), the checks in
:mod:`evvt_mj.validate.losses`.  Nothing here is used when ``mesh_efficiency`` is 1.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..params.groups import EVVTParams
from .native import MeshLosses

__all__ = [
    "LOSS_PLACEHOLDER_N",
    "LOSS_TENDON",
    "LOSS_INVWEIGHT_SCALE",
    "add_losses",
    "stiffen_losses",
    "mesh_losses",
]


#: frictionloss [N] of a loss tendon in the compiled model: only so that MuJoCo makes its
#: friction row (it makes one for frictionloss > 0); the C control callback sets the real
#: bound each step (evvt_mj/mjmodel/csrc/losses.c evvt_mesh_loss()).  Negligible without the callbacks (the
#: exported model run on its own is lossless to 1e-9 N).
LOSS_PLACEHOLDER_N = 1e-9


def add_losses(spec, p, timeconst) -> None:
    """The mesh losses (``gears.mesh_efficiency`` < 1, Modelica's ``LossyGear`` per mesh;
    evvt_mj/mjmodel/csrc/losses.c ``evvt_mesh_loss()``): the fixed tendons ``loss_sun`` = rs (th_s - th_c) and
    ``loss_ring`` = -rr (th_r - th_c) [m of pitch arc relative to the carrier], member A of
    every sun-planet and of every planet-ring mesh (those joints' part of the mesh tendons),
    each with MuJoCo's dry friction (a placeholder bound; the control callback sets the sum
    of its meshes' bounds each step) as stiff as the meshes (solreffriction timeconst,
    solimpfriction the mesh impedance); and per mesh a user sensor ``tooth_force_<mesh>``
    [N] that the sensor callback fills with the tangential tooth force after each solve."""
    g, so = p.gears, p.solver
    rs, rr = g.sun_radius, g.ring_radius
    for name, coefs in (
        ("loss_sun", (("sun", rs), ("carrier", -rs))),
        ("loss_ring", (("ring", -rr), ("carrier", rr))),
    ):
        t = spec.add_tendon(name=name)
        for joint, c in coefs:
            t.wrap_joint(joint, c)
        t.frictionloss = LOSS_PLACEHOLDER_N
        t.solref_friction = [timeconst, 1.0]
        t.solimp_friction = [so.mesh_impedance, so.mesh_impedance, 0.001, 0.5, 2]
    for i in range(g.n_planets):
        for kind in ("sun_planet", "planet_ring"):
            spec.add_sensor(
                name=f"tooth_force_{kind}_{i}",
                type=mujoco.mjtSensor.mjSENS_USER,
                dim=1,
                needstage=mujoco.mjtStage.mjSTAGE_ACC,
                datatype=mujoco.mjtDataType.mjDATATYPE_REAL,
                objtype=mujoco.mjtObj.mjOBJ_TENDON,
                objname=f"mesh_{kind}_{i}",
            )


#: The loss tendon of each mesh kind's member A (:func:`add_losses`).
LOSS_TENDON = {"sun_planet": "loss_sun", "planet_ring": "loss_ring"}

#: Scale on the loss tendons' ``tendon_invweight0`` in the compiled model.  MuJoCo's dry
#: friction is soft: a stuck friction row under force f slips at R f / b, its regulariser
#: R = (1 - d) / d x tendon_invweight0 (d the impedance, at most 0.9999) and b = 1 / dt
#: (timeconst 2 dt), so a held phase creeps (with the compiled value, one row per member
#: carrying all its meshes' friction).  invweight0 enters nothing else of these rows
#: (mj_makeImpedance's diagApprox), so scaling it is a stiffer impedance than the XML can
#: ask for: the creep falls with the scale, the breakaway loads and the motor torques
#: unchanged, down to a scale a few times below this one; smaller still, the stuck solve
#: drifts one way.  `evvt validate` reports the creep and the breakaway loads at this scale
#: (the "mesh losses: stiction" rows).
LOSS_INVWEIGHT_SCALE = 0.01


def stiffen_losses(m: mujoco.MjModel) -> None:
    """Scale the compiled model's loss tendons' ``tendon_invweight0`` by
    :data:`LOSS_INVWEIGHT_SCALE` (in place)."""
    for name in LOSS_TENDON.values():
        m.tendon_invweight0[m.tendon(name).id] *= LOSS_INVWEIGHT_SCALE


def mesh_losses(m: mujoco.MjModel, p: EVVTParams):
    """The lossy meshes of a compiled model as the C callbacks take them
    (:class:`evvt_mj.mjmodel.native.MeshLosses`), or None when ``gears.mesh_efficiency`` is 1.

    Call it before the simulator takes the dampers out of the model: an elastic mesh's
    damping is read from its tendon.  Refuses a model whose options would silently drop the
    losses (sensors, frictionloss or constraints disabled)."""
    g = p.gears
    if not g.lossy:
        return None
    off = int(m.opt.disableflags)
    for flag in ("mjDSBL_SENSOR", "mjDSBL_FRICTIONLOSS", "mjDSBL_CONSTRAINT"):
        if off & int(getattr(mujoco.mjtDisableBit, flag)):
            raise ValueError(
                f"gears.mesh_efficiency = {g.mesh_efficiency:g}: the model disables "
                f"{flag} (the mesh losses need sensors and tendon frictionloss)"
            )
    kind = g.mesh_kind

    def oid(obj, name):
        return mujoco.mj_name2id(m, obj, name)

    meshes = []
    for i in range(g.n_planets):
        for mesh in ("sun_planet", "planet_ring"):
            name = f"mesh_{mesh}_{i}"
            t = oid(mujoco.mjtObj.mjOBJ_TENDON, name)
            coef = {}
            for w in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
                dof = int(m.jnt_dofadr[m.wrap_objid[w]])
                coef[dof] = coef.get(dof, 0.0) + float(m.wrap_prm[w])
            lo, hi = m.tendon_range[t] if kind == "play" else m.tendon_lengthspring[t]
            meshes.append(
                {
                    "kind": kind,
                    "tendon": t,
                    "coef": coef,
                    "eq": oid(mujoco.mjtObj.mjOBJ_EQUALITY, name) if kind == "rigid" else -1,
                    "loss": oid(mujoco.mjtObj.mjOBJ_TENDON, LOSS_TENDON[mesh]),
                    "sensor_adr": int(
                        m.sensor_adr[oid(mujoco.mjtObj.mjOBJ_SENSOR, f"tooth_force_{mesh}_{i}")]
                    ),
                    "lo": float(lo),
                    "hi": float(hi),
                    "k": float(m.tendon_stiffness[t]),
                    "c": float(np.ravel(m.tendon_damping[t])[0]),
                }
            )
    return MeshLosses(g.mesh_efficiency, meshes)
