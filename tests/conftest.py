import sys
import types
from pathlib import Path

import pytest

from evvt_mj.params.presets import paper


@pytest.fixture(scope="session")
def paper_params():
    return paper()


@pytest.fixture
def fake_animation(monkeypatch):
    """``fake_animation(fail=None)`` puts a fake ``evvt_mj.render.animation`` in
    ``sys.modules`` for the test: its ``animate`` records each call in ``calls``, reports
    4 frames of progress and writes ``b"video"`` (or raises ``fail``)."""
    def install(fail=None):
        mod = types.ModuleType("evvt_mj.render.animation")
        mod.calls = []

        def animate(trajectory, out, params=None, progress=None, **kw):
            mod.calls.append(dict(trajectory=trajectory, out=out, params=params, **kw))
            if fail:
                raise fail
            for k in range(4):
                if progress:
                    progress(k + 1, 4)
            Path(out).write_bytes(b"video")
            return types.SimpleNamespace(path=Path(out), frames=4, render_ms_per_frame=1.5,
                                         total_s=0.25)
        mod.animate = animate
        mod.check_trajectory = lambda trajectory: None
        monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", mod)
        return mod
    return install


# Hypothesis: the same examples on every run and machine (the suite is deterministic);
# no per-example deadline (a loaded 2-core machine is not a failure).
from hypothesis import settings  # noqa: E402

settings.register_profile("evvt", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("evvt")
