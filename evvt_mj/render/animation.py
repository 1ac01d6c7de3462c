# evvt_mj.render.animation: offscreen animations of a run, from its trajectory (no re-simulation).
"""Offscreen animation of an EVVT run with ``mujoco.Renderer`` (MP4 or GIF).

An EVVT turns at hundreds of rpm while its phase moves by a few degrees, so a video
of the world frame is a blur.  The default is the **ring frame**: every body's angle
minus the ring's, so the ring (the crank-driven pulley) stands still, the carrier and
the sun turn by the phase change only (sun - ring = phase / 2 in camshaft degrees,
eq. (3)), and the planets spin about their pins.  The red markers on the sun and the
ring show the phase as the angle between them.  ``frame="world"`` renders the true
angles (use ``slowmo``).  Beside the 3-D view, a plot of phase against reference and
of the carrier-minus-ring speed, with a cursor at the frame's time.

The joint angles come from the trajectory's crank angle and phase by the gear
kinematics (eqs. (1), (3), (9); :func:`evvt_mj.model.home_state`), so any saved run
(``Trajectory.to_npz``) can be animated without simulating again.

The OpenGL backend is chosen when ``evvt_mj`` is imported (``evvt_mj._gl``: EGL, else
OSMesa, on a machine without a display).
"""
from __future__ import annotations

import math
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import _gl
from ..fileio import publish
from ..params import EVVTParams
from ..presets import paper

__all__ = ["FRAMES", "AnimationResult", "joint_angles", "Animator", "animate", "check_trajectory"]

#: Reference frames of the view.
FRAMES = ("ring", "world")
_FORMATS = (".mp4", ".gif")


@dataclass(frozen=True)
class AnimationResult:
    """What :func:`animate` wrote.

    Attributes
    ----------
    path : pathlib.Path
    frames : int
    render_ms_per_frame : float
        Mean MuJoCo render time per frame [ms] (3-D view only).
    compose_ms_per_frame : float
        Mean time per frame for the plot panel and encoding [ms].
    total_s : float
        Wall time of the whole animation [s].
    video_s : float
        Length of the video [s].
    """

    path: Path
    frames: int
    render_ms_per_frame: float
    compose_ms_per_frame: float
    total_s: float
    video_s: float


def joint_angles(params: EVVTParams, crank_deg: float, phase_deg: float,
                 frame: str = "ring") -> dict:
    """Joint angles [rad] of the model at a crank angle and a phase [crank deg].

    The ring turns at half crank speed; with the ring held, carrier - ring =
    (sun - ring) / k and sun - ring = phase / 2 [cam deg] (eqs. (3), (7)); the planets
    turn by -(nr/np) (carrier - ring) on their pins (eq. (9)).  In the ring frame the
    ring's angle is subtracted from every absolute joint.
    """
    from ..model import home_state

    if frame not in FRAMES:
        raise ValueError(f"frame = {frame!r}: must be one of {FRAMES}")
    q, _ = home_state(params, float(phase_deg), params.engine.rpm)
    if frame == "world":
        ring = math.radians(float(crank_deg)) / 2.0
        for name in ("ring", "carrier", "sun"):
            q[name] += ring
    return q


class Animator:
    """Renders frames of one parameter set (keeps the model and the renderer).

    Parameters
    ----------
    params : EVVTParams
    width, height : int
        Size of the 3-D view [pixels].
    """

    def __init__(self, params: EVVTParams | None = None, width: int = 640, height: int = 480):
        _gl.require()
        import mujoco

        from ..model import build_model

        self.params = paper() if params is None else params
        for name, v in (("width", width), ("height", height)):
            if not isinstance(v, (int, np.integer)) or v < 16 or v > 4096:
                raise ValueError(f"{name} = {v!r}: must be an integer in 16 .. 4096 pixels")
        m = build_model(self.params, teeth=True)
        m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), int(width))
        m.vis.global_.offheight = max(int(m.vis.global_.offheight), int(height))
        m.vis.quality.shadowsize = 1024
        self.model, self.data = m, mujoco.MjData(m)
        self._mj = mujoco
        try:
            self.renderer = mujoco.Renderer(m, int(height), int(width))
        except Exception as e:   # no usable GL context
            raise RuntimeError(
                f"offscreen rendering failed with MUJOCO_GL={os.environ.get('MUJOCO_GL')!r}: "
                f"{str(e).splitlines()[0]}; {_gl.advice()}") from e
        self.options = mujoco.MjvOption()
        self.options.geomgroup[:] = 1                 # teeth (group 3) and markers (group 2)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        g = self.params.gears
        self.camera.lookat[:] = [0.0, 0.0, 0.0]
        self.camera.distance = 3.4 * (g.ring_radius + 3 * g.module)
        self.camera.azimuth, self.camera.elevation = 90.0, -90.0
        self._adr = {j: int(m.jnt_qposadr[m.joint(j).id]) for j in
                     ["ring", "carrier", "sun"] + [f"planet_{i}" for i in range(g.n_planets)]}

    def render(self, crank_deg: float, phase_deg: float, frame: str = "ring") -> np.ndarray:
        """One RGB frame (height, width, 3) uint8."""
        q = joint_angles(self.params, crank_deg, phase_deg, frame)
        for name, adr in self._adr.items():
            self.data.qpos[adr] = q[name]
        self._mj.mj_kinematics(self.model, self.data)
        self.renderer.update_scene(self.data, camera=self.camera, scene_option=self.options)
        flags = self.renderer.scene.flags
        flags[self._mj.mjtRndFlag.mjRND_SHADOW] = 0       # top-down view: shadows cost 2x
        flags[self._mj.mjtRndFlag.mjRND_REFLECTION] = 0
        return self.renderer.render()

    def close(self):
        self.renderer.close()


def _plot_panel(tr, width: int, height: int):
    """Static plot of the run and a function mapping time -> cursor pixel column."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dpi = 100
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(width / dpi, height / dpi), dpi=dpi,
                                 sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    t = tr.t_s
    if np.any(np.isfinite(tr.reference_deg)):
        ax.plot(t, tr.reference_deg, "k--", lw=1, label="reference")
    ax.plot(t, tr.phase_deg, color="C0", lw=1.4, label="phase")
    ax.set_ylabel("cam phase [crank deg]", fontsize=8)
    ax.legend(fontsize=7, loc="best")
    d = (tr.carrier_speed_rad_s - tr.ring_speed_rad_s) * 30.0 / math.pi
    bx.plot(t, d, color="C1", lw=0.8)
    bx.set_ylabel("motor - ring [rpm]", fontsize=8)
    bx.set_xlabel("time [s]", fontsize=8)
    for a in (ax, bx):
        a.tick_params(labelsize=7)
        a.grid(True, alpha=0.3)
    fig.tight_layout(pad=0.4)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    x0, _ = ax.transData.transform((t[0], 0.0))
    x1, _ = ax.transData.transform((t[-1], 0.0))
    (_, top), (_, bottom) = ax.transAxes.transform((0, 1)), bx.transAxes.transform((0, 0))
    plt.close(fig)
    h = img.shape[0]
    span = (int(h - top), int(h - bottom))

    def column(time_s):
        f = (time_s - t[0]) / max(t[-1] - t[0], 1e-12)
        return int(round(x0 + f * (x1 - x0)))

    return img, column, span


def _writer(path: Path, fps: float):
    import imageio.v2 as iio

    if path.suffix.lower() == ".mp4":
        return iio.get_writer(str(path), format="FFMPEG", fps=fps, codec="libx264",
                              quality=7, macro_block_size=8, ffmpeg_log_level="error")
    return iio.get_writer(str(path), format="GIF", mode="I", duration=1000.0 / fps, loop=0)


def check_trajectory(trajectory) -> None:
    """ValueError unless ``trajectory`` can be animated: columns ``t_s`` [s],
    ``crank_deg`` and ``phase_deg`` [crank deg] present, at least one row, every value
    finite, time increasing."""
    for c in ("t_s", "crank_deg", "phase_deg"):
        if c not in trajectory.data:
            raise ValueError(f"trajectory: column {c!r} missing")
        v = np.asarray(trajectory.data[c], dtype=float)
        if v.size == 0:
            raise ValueError("trajectory: no samples (zero rows)")
        bad = int(np.count_nonzero(~np.isfinite(v)))
        if bad:
            raise ValueError(f"trajectory: column {c!r} has {bad} of {v.size} values not "
                             "finite (NaN or inf); the animation needs every one")
    if np.any(np.diff(np.asarray(trajectory.data["t_s"], dtype=float)) <= 0):
        raise ValueError("trajectory: column 't_s' is not increasing")


def animate(trajectory, out, params: EVVTParams | None = None, *, width: int = 640,
            height: int = 480, fps: float = 30.0, slowmo: float = 1.0, frame: str = "ring",
            plot: bool = True, progress=None) -> AnimationResult:
    """Render a run's trajectory to an MP4 or GIF.

    Parameters
    ----------
    trajectory : evvt_mj.trajectory.Trajectory
        Any run (``Simulator.run``, ``run_closed_loop(...).trajectory``,
        ``Trajectory.from_npz``): needs ``t_s``, ``crank_deg`` and ``phase_deg``.
    out : path
        ``.mp4`` (H.264, imageio-ffmpeg) or ``.gif``; written atomically.
    params : EVVTParams, optional
        Geometry to draw; default the run's own (``trajectory.meta["params"]``), else
        the paper preset.
    width, height : int
        Size of the whole frame [pixels]; with ``plot`` the 3-D view takes the left
        55 % and the plot the rest.
    fps : float
        Frames per second of the video.
    slowmo : float
        Slow-motion factor: the video lasts ``slowmo`` times the run.
    frame : {'ring', 'world'}
        The view's reference frame (see the module docstring).
    plot : bool
        Draw the phase / speed plot beside the 3-D view.
    progress : callable, optional
        ``progress(done, total)`` after each frame.
    """
    out = Path(out)
    if out.suffix.lower() not in _FORMATS:
        raise ValueError(f"out = {str(out)!r}: the extension must be one of {_FORMATS}")
    for name, v in (("fps", fps), ("slowmo", slowmo)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r}: must be a finite number > 0")
    if frame not in FRAMES:
        raise ValueError(f"frame = {frame!r}: must be one of {FRAMES}")
    check_trajectory(trajectory)
    if params is None:
        meta = getattr(trajectory, "meta", {}) or {}
        params = EVVTParams.from_dict(meta["params"]) if "params" in meta else paper()
    t_all = np.asarray(trajectory.t_s, dtype=float)
    video_s = (t_all[-1] - t_all[0]) * slowmo
    n = max(1, int(math.floor(video_s * fps + 1e-9)) + 1)
    times = t_all[0] + np.arange(n) / fps / slowmo
    crank = np.interp(times, t_all, trajectory.crank_deg)
    phase = np.interp(times, t_all, trajectory.phase_deg)

    wp = int(0.45 * width) // 2 * 2 if plot else 0
    w3 = width - wp
    t0 = time.perf_counter()
    anim = Animator(params, w3, height)
    panel = _plot_panel(trajectory, wp, height) if plot else None
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=out.stem + ".", suffix=out.suffix, dir=out.parent)
    os.close(fd)
    t_render = t_compose = 0.0
    try:
        w = _writer(Path(tmp), fps)
        try:
            for k in range(n):
                a = time.perf_counter()
                img = anim.render(crank[k], phase[k], frame)
                b = time.perf_counter()
                if panel is not None:
                    bg, column, (y0, y1) = panel
                    side = bg.copy()
                    x = min(max(column(times[k]), 0), side.shape[1] - 1)
                    side[y0:y1, max(x - 1, 0):x + 1] = (220, 30, 30)
                    img = np.concatenate([img, side[:height, :wp]], axis=1)
                w.append_data(img)
                t_compose += time.perf_counter() - b
                t_render += b - a
                if progress:
                    progress(k + 1, n)
        finally:
            w.close()
        publish(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    finally:
        anim.close()
    return AnimationResult(out, n, 1e3 * t_render / n, 1e3 * t_compose / n,
                           time.perf_counter() - t0, n / fps)
