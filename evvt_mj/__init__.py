# evvt_mj: electric variable valve timing (EVVT) actuator on MuJoCo.
"""evvt_mj: a planetary EVVT actuator after Ren & Zhu (ASME JDSMC 2014) as a MuJoCo
multibody model, its analytic twin, and a simulator.

Data flows one way: parameters (:mod:`evvt_mj.params`, presets :mod:`evvt_mj.presets`)
-> model (:mod:`evvt_mj.model`) -> simulation (:mod:`evvt_mj.simulator`,
:mod:`evvt_mj.closedloop`) -> :class:`~evvt_mj.trajectory.Trajectory` -> analysis.

The package is layered (a test on the import graph keeps it so):

* ``evvt_mj`` itself: the core library named below;
* :mod:`evvt_mj.ident`: PRBS, q-Markov COVER and the closed-loop identification experiment;
* :mod:`evvt_mj.render`: figures, offscreen animation, the interactive viewer;
* :mod:`evvt_mj.studies`: the reproduction of the paper's studies (its tables as data);
* :mod:`evvt_mj.sweep`: calibration maps and Monte Carlo over closed-loop runs, on local
  processes or a dask cluster (``evvt sweep``);
* :mod:`evvt_mj.cli`: the ``evvt`` command, one module per command.

The names below are imported on first use, so ``import evvt_mj`` stays cheap (MuJoCo,
python-control and SciPy load only when a name that needs them is touched).

>>> from evvt_mj import paper, run_closed_loop, transition
>>> import controllers
>>> run = run_closed_loop(controllers.make("occ"), transition(), paper(), rpm=1500.0)
"""
from importlib import import_module as _import_module

from . import _gl

_gl.select()                # MUJOCO_GL for headless machines, before mujoco is imported

__version__ = "0.1.0"

#: public name -> the module that defines it
_EXPORTS = {
    # parameters and presets
    "EVVTParams": "params", "GearParams": "params", "MotorParams": "params",
    "GovernorParams": "params", "EngineParams": "params", "CamLoadParams": "params",
    "OilParams": "params", "SolverParams": "params", "SensorParams": "params",
    "paper": "presets", "bench": "presets", "PRESETS": "presets",
    "load_toml": "paramfile", "dump_toml": "paramfile",
    # model and simulation
    "build_model": "model", "export_model": "model", "model_path": "model",
    "Simulator": "simulator", "rpm_to_ring_speed": "simulator",
    "Trajectory": "trajectory",
    "run_closed_loop": "closedloop", "ClosedLoopRun": "closedloop",
    "MujocoPlant": "plants", "AnalyticPlant": "plants", "CamSensor": "sensor",
    # references (crank angle and engine cycles)
    "Reference": "references", "Step": "references", "Square": "references",
    "Sine": "references", "Samples": "references", "Ramps": "references",
    "transition": "references", "bench_transition": "references",
    # the analytic twin and its checks
    "analytic": None, "validate": None, "lti": None,
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'evvt_mj' has no attribute {name!r}")
    where = _EXPORTS[name]
    value = (_import_module(f".{name}", __name__) if where is None
             else getattr(_import_module(f".{where}", __name__), name))
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
