"""evvt view: the per-period stepping loop (against run_closed_loop), the real-time loop
under a fake viewer, and the headless path."""

import contextlib
import io
import math

import numpy as np
import pytest

import controllers
from evvt_mj.params.presets import paper
from evvt_mj.render import viewer
from evvt_mj.sim.closedloop import run_closed_loop
from evvt_mj.sim.references import transition


class FakeViewer:
    """is_running() for ``n`` syncs; records sync calls and overlay texts."""

    def __init__(self, n):
        self.n, self.syncs, self.texts = n, 0, []

    def is_running(self):
        return self.syncs < self.n

    def sync(self):
        self.syncs += 1

    def lock(self):
        return contextlib.nullcontext()

    def set_texts(self, t):
        self.texts.append(t)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def _loop(teeth=False, **kw):
    return viewer.ControlLoop(
        controllers.make("occ", ff_tau_s=0.0), transition(), paper(), 1500.0, teeth=teeth, **kw
    )


def test_control_loop_matches_run_closed_loop():
    """Stepping period by period is the loop of evvt_mj.sim.closedloop: same phase, same
    commands (the reference starts after one cycle; 20 periods = 0.1 s cross it)."""
    n = 20
    loop = _loop()
    phase, cmd = [], []
    for _ in range(n):
        loop.step()
        cmd.append(loop.command_deg_s)
        phase.append(loop.phase_deg())
    assert loop.time == pytest.approx(n * 5e-3) and loop.k == n
    ref = run_closed_loop(
        controllers.make("occ", ff_tau_s=0.0),
        transition(),
        paper(),
        rpm=1500.0,
        duration_s=n * 5e-3,
    )
    tr = ref.trajectory
    np.testing.assert_allclose(cmd, tr.command_deg_s[:n], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(phase, tr.phase_deg[1 : n + 1], rtol=1e-9, atol=1e-9)
    assert math.isfinite(loop.measured_deg) and "phase" in loop.status()


def test_control_loop_reset_restarts():
    loop = _loop(teeth=True)
    for _ in range(3):
        loop.step()
    loop.reset()
    assert loop.time == 0.0 and loop.k == 0
    assert loop.phase_deg() == pytest.approx(42.5, abs=1e-6)


def test_run_viewer_syncs_every_period_and_keeps_real_time():
    loop = _loop()
    now = [100.0]
    slept = []

    def sleep(s):
        slept.append(s)
        now[0] += s

    v = FakeViewer(4)
    assert viewer.run_viewer(loop, v, slowmo=2.0, clock=lambda: now[0], sleep=sleep) == 4
    assert v.syncs == 4 and loop.k == 4 and len(v.texts) == 4
    assert sum(slept) == pytest.approx(4 * 5e-3 * 2.0)  # 2x slower than real time
    loop2 = _loop()
    v2 = FakeViewer(100)
    viewer.run_viewer(loop2, v2, duration_s=0.015, sleep=lambda s: None)
    assert loop2.k == 3 and v2.syncs == 3


def test_view_headless_prints_one_line_and_builds_nothing():
    err = io.StringIO()
    built = []
    rc = viewer.view(lambda: built.append(1), environ={"HOME": "/x"}, out=err)
    assert rc == 1 and not built
    assert err.getvalue() == viewer.NO_DISPLAY + "\n"
    assert not viewer.display_available({"DISPLAY": ""})
    assert viewer.display_available({"WAYLAND_DISPLAY": "wayland-0"})


def test_view_with_display_runs_the_loop_in_the_passive_viewer(monkeypatch):
    import mujoco.viewer

    seen = {}

    def launch_passive(model, data, **kw):
        seen["model"], seen["data"] = model, data
        return FakeViewer(3)

    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch_passive)
    loop = _loop()
    assert viewer.view(lambda: loop, environ={"DISPLAY": ":0"}) == 0
    assert seen["model"] is loop.sim.model and seen["data"] is loop.sim.data and loop.k == 3
