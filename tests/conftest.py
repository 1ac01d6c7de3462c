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
    if (
        config.pluginmanager.hasplugin("xdist")
        and not hasattr(config, "workerinput")
        and config.option.numprocesses is None
        and not config.option.tx
    ):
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


#: A user's own controllers, in a module outside the package (``myctl.py``): named
#: ``myctl:make`` etc. on the command line and in sweep specs.
OWN_CONTROLLERS = '''
import controllers
from controllers import Controller


def make():
    """The pd preset, by a factory of its own."""
    return controllers.make("pd")


class PDLike(Controller):
    """The pd preset inside a Controller subclass that takes no arguments."""

    def __init__(self):
        super().__init__()
        self._inner = controllers.make("pd")

    def reset(self, reference_deg, measured_deg, ring_speed_deg_s):
        self._inner.reset(reference_deg, measured_deg, ring_speed_deg_s)

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        return self._inner.update(reference_deg, measured_deg, ring_speed_deg_s)


class Hold(Controller):
    """No __init__: the default period; the ring speed, as the none preset."""

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        return float(ring_speed_deg_s)


class Factories:
    pd = staticmethod(make)


def not_a_controller():
    return 3.0


def needs_args(kp):
    return controllers.make("pd", kp=kp)


INSTANCE = controllers.make("pd")
NUMBER = 7
'''


@pytest.fixture
def own_controller(tmp_path, monkeypatch):
    """A folder with ``myctl.py`` (:data:`OWN_CONTROLLERS`) and ``broken.py`` (raises on
    import), on ``sys.path`` for this test; returns the folder (the PYTHONPATH of a
    subprocess)."""
    d = tmp_path / "own"
    d.mkdir()
    (d / "myctl.py").write_text(OWN_CONTROLLERS)
    (d / "broken.py").write_text('raise RuntimeError("broken on purpose")\n')
    monkeypatch.syspath_prepend(str(d))
    for name in ("myctl", "broken"):
        sys.modules.pop(name, None)
    yield d
    for name in ("myctl", "broken"):
        sys.modules.pop(name, None)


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
            return types.SimpleNamespace(
                path=Path(out), frames=4, render_ms_per_frame=1.5, total_s=0.25
            )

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
