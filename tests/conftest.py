import sys
import types
from pathlib import Path

import pytest

from evvt_mj.params.presets import paper


@pytest.hookimpl(wrapper=True)
def pytest_cmdline_main(config):
    """The suite on every core: pytest-xdist's ``-n auto`` unless ``-n`` (or ``--tx``) is
    given, pytest-xdist is off (``-p no:xdist``) or absent, or this is one of its workers.
    Each worker is a process of its own (MuJoCo's callbacks are process-global)."""
    if (config.pluginmanager.hasplugin("xdist") and not hasattr(config, "workerinput")
            and config.option.numprocesses is None and not config.option.tx):
        config.option.numprocesses = "auto"
    return (yield)


def pytest_collection_modifyitems(config, items):
    """On a pytest-xdist worker, the slow tests first (in their order; every worker sorts
    alike): started early, the longest ones do not leave one worker running alone at the
    end while the other has nothing left."""
    if hasattr(config, "workerinput"):
        items.sort(key=lambda item: item.get_closest_marker("slow") is None)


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
