"""The public names of ``evvt_mj`` (its ``__init__``): each resolves to the object its
module defines, and importing the package alone stays cheap."""

import subprocess
import sys

import pytest

import evvt_mj


@pytest.mark.parametrize("name", [n for n in evvt_mj.__all__ if n != "__version__"])
def test_public_name_is_the_modules_own(name):
    import importlib

    obj = getattr(evvt_mj, name)
    if name in evvt_mj._MODULES:  # a module: evvt_mj.analytic, .lti, .validate
        assert obj is importlib.import_module(f"evvt_mj.{evvt_mj._MODULES[name]}")
    else:
        assert obj is getattr(importlib.import_module(f"evvt_mj.{evvt_mj._EXPORTS[name]}"), name)


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'Simulatr'"):
        evvt_mj.Simulatr  # noqa: B018


def test_import_is_cheap():
    """``import evvt_mj`` loads neither MuJoCo nor python-control, SciPy or matplotlib."""
    code = (
        "import sys, evvt_mj; heavy = [m for m in ('mujoco', 'control', 'scipy', "
        "'matplotlib') if m in sys.modules]; print(','.join(heavy))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == ""


def test_readme_example_runs_on_public_names():
    from evvt_mj import Simulator, paper

    sim = Simulator(paper(oil__temperature_c=90.0))
    sim.reset(phase_deg=10.0, rpm=1500.0)
    tr = sim.run(0.02, command_deg_s=sim.ring_speed_deg_s() + 2.0)
    assert tr.t_s[-1] == pytest.approx(0.02, abs=1e-3)
