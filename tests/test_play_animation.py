"""The sun in the meshes' play: recorded (trajectory.PLAY_COLUMNS), drawn at its angle and
shown on the caption's gauge."""

import math

import numpy as np
import pytest

from evvt_mj.params.presets import paper
from evvt_mj.physics import meshes
from evvt_mj.render.animation import _captioner, joint_angles
from evvt_mj.sim.simulator import Simulator
from evvt_mj.sim.trajectory import PLAY_COLUMNS


def test_play_is_recorded_only_with_moving_meshes():
    """A run with play records play_deg (the sun's offset 2 sigma, crank deg), within the
    play's half width plus the flanks' impacts; the paper's meshes record none."""
    sim = Simulator(paper(gears__backlash=2e-4))
    sim.reset(rpm=1500.0)
    tr = sim.run(0.1, command_deg_s=sim.ring_speed_deg_s())
    half = math.degrees(meshes.backlash_play(sim.params)) * 2.0 / 2.0  # crank deg
    assert set(PLAY_COLUMNS) <= set(tr.data)
    play = np.asarray(tr.data["play_deg"])
    assert np.max(np.abs(play)) < 1.3 * half and np.ptp(play) > 1.5 * half  # both flanks
    rigid = Simulator(paper()).run(0.01, command_deg_s=None)
    assert "play_deg" not in rigid.data


@pytest.mark.parametrize("play", [0.0, 0.8, -0.5])
def test_joint_angles_put_the_sun_in_its_play(play):
    """The gear set keeps the phase (sun - ring = phase / 2 cam deg), the sun sits 2 sigma
    = play_deg off its rigid-mesh angle, each mesh takes half (x_sp = -x_pr)."""
    p = paper(gears__backlash=2e-4)
    g = p.gears
    q = joint_angles(p, 0.0, 21.0, play_deg=play)
    assert q["sun"] - q["ring"] == pytest.approx(math.radians(21.0) / 2, abs=1e-15)
    sigma = (q["sun"] - q["ring"]) - g.k * (q["carrier"] - q["ring"])
    assert math.degrees(sigma) * 2 == pytest.approx(play, abs=1e-12)
    x_sp = g.sun_radius * (q["sun"] - q["carrier"]) + g.planet_radius * q["planet_0"]
    x_pr = g.planet_radius * q["planet_0"] - g.ring_radius * (q["ring"] - q["carrier"])
    assert x_sp == pytest.approx(-x_pr, abs=1e-15)
    assert x_sp - x_pr == pytest.approx(sigma * g.sun_radius, abs=1e-15)


def _dot_x(strip):
    red = (strip[..., 0] > 200) & (strip[..., 1] < 60) & (strip[..., 2] < 60)
    ys, xs = np.nonzero(red)
    return xs.mean()


def test_the_gauge_shows_where_the_sun_is():
    h0, plain = _captioner(352, 480)
    h1, draw = _captioner(352, 480, play=True)
    assert h1 > h0  # one more row for the gauge
    lines = ["t = 0.1 s", "phase 20.0 crank deg", "markers 10.0 cam deg apart"]
    left, mid, right = (_dot_x(draw(lines, g)) for g in (-1.0, 0.0, 1.0))
    assert left < mid < right and mid - left == pytest.approx(right - mid, abs=1.5)
    assert _dot_x(draw(lines, 5.0)) == pytest.approx(right, abs=0.5)  # clipped at a flank
    im = plain(lines)  # no gauge without play
    assert not np.any((im[..., 0] > 200) & (im[..., 1] < 60) & (im[..., 2] < 60))
