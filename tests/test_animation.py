"""Offscreen animation (issue 5, items 1 and 7): frames, MP4 and GIF, kinematics."""
import math

import numpy as np
import pytest

from evvt_mj.render.animation import Animator, animate, joint_angles
from evvt_mj.presets import paper
from evvt_mj.simulator import Simulator


@pytest.fixture(scope="module")
def animator():
    a = Animator(paper(), 160, 120)
    yield a
    a.close()


def test_frame_is_not_blank_and_changes_with_the_phase(animator):
    f0 = animator.render(0.0, 5.0)
    f1 = animator.render(0.0, 40.0)
    assert f0.shape == (120, 160, 3) and f0.dtype == np.uint8
    assert f0.std() > 20                                  # a picture, not a flat colour
    assert np.mean(np.abs(f0.astype(int) - f1)) > 1.0     # the sun and carrier moved
    np.testing.assert_array_equal(f0, animator.render(720.0, 5.0))   # ring frame: crank-free
    assert np.mean(np.abs(animator.render(90.0, 5.0, "world").astype(int) - f0)) > 1.0


def test_joint_angles_follow_the_gear_kinematics():
    p = paper()
    q = joint_angles(p, crank_deg=0.0, phase_deg=20.0)
    assert q["ring"] == 0.0
    assert q["sun"] - q["ring"] == pytest.approx(math.radians(20.0) / 2)      # eq. (3)
    assert q["carrier"] - q["ring"] == pytest.approx(math.radians(10.0) / p.gears.k)
    w = joint_angles(p, crank_deg=100.0, phase_deg=20.0, frame="world")
    assert w["ring"] == pytest.approx(math.radians(50.0))
    assert w["sun"] - w["ring"] == pytest.approx(q["sun"])
    with pytest.raises(ValueError, match="frame = 'x'"):
        joint_angles(p, 0.0, 0.0, frame="x")


@pytest.fixture(scope="module")
def trajectory():
    sim = Simulator(paper())
    sim.reset(phase_deg=10.0, rpm=1500.0)
    return sim.run(0.2, command_deg_s=sim.ring_speed_deg_s() + 30.0)


@pytest.mark.parametrize("ext", [".mp4", ".gif"])
def test_video_decodes_to_the_asked_number_of_frames(tmp_path, trajectory, ext):
    import imageio.v2 as iio

    calls = []
    res = animate(trajectory, tmp_path / f"run{ext}", width=192, height=144, fps=20.0,
                  slowmo=2.0, progress=lambda k, n: calls.append((k, n)))
    n = int(math.floor((trajectory.t_s[-1] - trajectory.t_s[0]) * 2.0 * 20.0 + 1e-9)) + 1
    assert res.frames == n and calls[-1] == (n, n)
    if ext == ".mp4":
        r = iio.get_reader(res.path)
        assert r.count_frames() == n
        frames = [r.get_data(0), r.get_data(n - 1)]
    else:
        frames = iio.mimread(res.path)
        assert len(frames) == n
        frames = [frames[0], frames[-1]]
    assert frames[0].shape[:2] == (144, 192)
    assert np.mean(np.abs(frames[0][..., :3].astype(int) - frames[1][..., :3])) > 0.5
    assert not list(tmp_path.glob("*.tmp*")) and len(list(tmp_path.iterdir())) == 1


def test_bad_arguments(tmp_path, trajectory):
    with pytest.raises(ValueError, match="extension"):
        animate(trajectory, tmp_path / "x.avi")
    with pytest.raises(ValueError, match="fps = 0"):
        animate(trajectory, tmp_path / "x.gif", fps=0)
    with pytest.raises(ValueError, match="width = 8"):
        Animator(paper(), 8, 100)
    assert not list(tmp_path.iterdir())
