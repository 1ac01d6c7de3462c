"""Offscreen animation: frames, MP4 and GIF, kinematics."""

import math

import numpy as np
import pytest

from evvt_mj.params.presets import paper
from evvt_mj.render.animation import Animator, animate, caption, joint_angles
from evvt_mj.sim.simulator import Simulator


@pytest.fixture(scope="module")
def animator():
    a = Animator(paper(), 160, 120)
    yield a
    a.close()


def test_frame_is_not_blank_and_changes_with_the_phase(animator):
    f0 = animator.render(0.0, 5.0)
    f1 = animator.render(0.0, 40.0)
    assert f0.shape == (120, 160, 3) and f0.dtype == np.uint8
    assert f0.std() > 20  # a picture, not a flat colour
    assert np.mean(np.abs(f0.astype(int) - f1)) > 1.0  # the sun and carrier moved
    np.testing.assert_array_equal(f0, animator.render(720.0, 5.0))  # ring frame: crank-free
    assert np.mean(np.abs(animator.render(90.0, 5.0, "world").astype(int) - f0)) > 1.0


def test_view_has_a_white_background_not_black_margins(animator):
    """The 3-D view's background is the plot's white: the side columns and the corners
    (outside the ring) are white, and no column of the frame is black."""
    f = animator.render(0.0, 20.0).astype(int)
    for col in (f[:, 0], f[:, -1], f[:3, :3].reshape(-1, 3), f[-3:, -3:].reshape(-1, 3)):
        assert col.min() >= 235, col.min()
    assert (f.max(axis=(0, 2)) > 60).all()  # no black column anywhere


def test_caption_states_time_speed_phase_and_the_markers_cam_degrees():
    assert caption(0.2, 15.3, 15.8, 1500.0) == [
        "t = 0.200 s, engine 1500 rpm",
        "phase 15.3 (ref. 15.8) crank deg",
        "markers 7.7 cam deg apart",
    ]
    assert caption(1.0, 20.0, float("nan"), 600.0)[1] == "phase 20.0 crank deg"


def test_joint_angles_follow_the_gear_kinematics():
    p = paper()
    q = joint_angles(p, crank_deg=0.0, phase_deg=20.0)
    assert q["ring"] == 0.0
    assert q["sun"] - q["ring"] == pytest.approx(math.radians(20.0) / 2)  # eq. (3)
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
    res = animate(
        trajectory,
        tmp_path / f"run{ext}",
        width=192,
        height=144,
        fps=20.0,
        slowmo=2.0,
        progress=lambda k, n: calls.append((k, n)),
    )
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


def test_frame_at_480x360_has_a_caption_and_no_black_margins(tmp_path, trajectory):
    """The whole frame at 480x360: the caption strip above the view has text in its
    top-left corner, the view's sides are white, and no column is black."""
    import imageio.v2 as iio

    res = animate(trajectory, tmp_path / "a.gif", width=480, height=360, fps=5.0)
    f = iio.mimread(res.path)[0][..., :3].astype(int)
    assert f.shape == (360, 480, 3)
    assert (f.max(axis=(0, 2)) > 60).all()
    assert f[:, 0].min() >= 235 and f[-1, :200].min() >= 235  # white edges of the view
    text = f[:20, :150]
    assert (text.max(axis=2) < 100).sum() > 50  # dark caption glyphs
