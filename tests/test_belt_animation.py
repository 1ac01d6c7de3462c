"""The belt's crank pulley in the model and the animation."""

import math

import mujoco
import numpy as np
import pytest

from evvt_mj.mjmodel.build import build_model
from evvt_mj.params.presets import bench, paper
from evvt_mj.render.animation import Animator, caption, joint_angles
from evvt_mj.sim.closedloop import run_closed_loop
from evvt_mj.sim.simulator import Simulator
from evvt_mj.sim.trajectory import BELT_COLUMNS


def test_the_pulley_is_visual_only_and_only_behind_a_belt():
    """The crank body keeps its explicit inertia (1e-3 kg, 1e-7 kg m^2) with the pulley's
    geoms on it, none of which collides; the rigid model has none."""
    m = build_model(paper(belt__stiffness=300.0))
    crank = m.body("crank")
    assert crank.mass[0] == 1e-3 and np.all(crank.inertia == 1e-7)
    names = [m.geom(i).name for i in range(m.ngeom) if m.geom_bodyid[i] == crank.id]
    assert {"crank_pulley", "crank_marker"} <= set(names) and len(names) == 6
    for n in names:
        assert m.geom(n).contype[0] == 0 and m.geom(n).conaffinity[0] == 0
    # the pulley reaches past the ring's plate, so it shows around the ring
    assert m.geom("crank_pulley").size[0] > m.geom("ring_plate").size[0] + 0.005
    rigid = build_model(paper())
    assert mujoco.mj_name2id(rigid, mujoco.mjtObj.mjOBJ_GEOM, "crank_pulley") == -1


def test_belt_runs_record_the_phaser_and_rigid_runs_do_not():
    """Behind a belt both Simulator.run and the closed loop record phaser_deg (sun - ring),
    the timing minus twice the belt's twist; the rigid drive's trajectories keep their
    columns."""
    from controllers import bench_p
    from evvt_mj.sim.references import Reference

    p = bench(belt__stiffness=1000.0, belt__damping=0.05)
    sim = Simulator(p)
    sim.reset(phase_deg=20.0, rpm=1500)
    tr = sim.run(0.02, command_deg_s=sim.ring_speed_deg_s())
    assert set(BELT_COLUMNS) <= set(tr.data)
    assert tr.data["phaser_deg"][-1] == sim.phaser_deg() != sim.phase_deg()
    run = run_closed_loop(
        bench_p(), Reference(initial_deg=20.0), params=p, rpm=1500, duration_s=0.02
    )
    assert np.all(np.isfinite(run.trajectory.data["phaser_deg"]))
    rigid = Simulator(bench())
    rigid.reset(phase_deg=20.0, rpm=1500)
    assert "phaser_deg" not in rigid.run(0.01, command_deg_s=rigid.ring_speed_deg_s()).data


def test_joint_angles_turn_the_crank_pulley_by_the_twist():
    """Timing 20, phaser 14 crank deg: a twist (ring - crank) of 3 cam deg; the gear set
    at the phaser's angle; in the world frame the crank at half the crank angle."""
    p = paper(belt__stiffness=300.0)
    q = joint_angles(p, 0.0, 20.0, phaser_deg=14.0)
    assert q["ring"] == 0.0 and q["crank"] == pytest.approx(-math.radians(3.0))
    assert q["sun"] - q["ring"] == pytest.approx(math.radians(7.0))  # eq. (3)
    w = joint_angles(p, 100.0, 20.0, frame="world", phaser_deg=14.0)
    assert w["crank"] == pytest.approx(math.radians(50.0))
    assert w["ring"] - w["crank"] == pytest.approx(math.radians(3.0))
    assert w["sun"] - w["ring"] == pytest.approx(q["sun"])
    # no phaser column (or a rigid drive): no twist, as before
    assert joint_angles(p, 0.0, 20.0)["crank"] == 0.0
    assert "crank" not in joint_angles(paper(), 0.0, 20.0, phaser_deg=14.0)


def test_the_twist_moves_only_the_pulley_in_the_frame():
    """Same phaser, two timings: only the pulley's marker moves, outside the ring."""
    a = Animator(paper(belt__stiffness=300.0), 200, 200)
    try:
        f0 = a.render(0.0, 20.0, phaser_deg=20.0).astype(int)
        f1 = a.render(0.0, 30.0, phaser_deg=20.0).astype(int)  # 5 cam deg of twist
    finally:
        a.close()
    moved = np.argwhere(np.abs(f1 - f0).max(axis=2) > 30)
    assert len(moved) > 5
    r = np.hypot(moved[:, 0] - 99.5, moved[:, 1] - 99.5)
    # the ring's outer edge (its rim's top face, 49.6 mm seen from 158 mm) is 75 px from the
    # centre of this 200 px view; measured: nothing moved inside 75.7 px
    assert r.min() > 74, r.min()


def test_caption_gives_the_twist_behind_a_belt():
    """Short enough for the 3-D view of a 640 px frame (352 px: "markers 0.7 cam deg apart,
    belt twist 2.61 cam deg" was cut there)."""
    lines = caption(0.2, 20.0, float("nan"), 1500.0, phaser_deg=14.0)
    assert lines[2] == "markers 7.0, belt twist 3.00 cam deg"
