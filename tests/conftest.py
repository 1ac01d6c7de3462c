import sys

import pytest

from evvt_mj.params.presets import paper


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


# Hypothesis: the same examples on every run and machine (the suite is deterministic);
# no per-example deadline (a loaded 2-core machine is not a failure).
from hypothesis import settings  # noqa: E402

settings.register_profile("evvt", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("evvt")
