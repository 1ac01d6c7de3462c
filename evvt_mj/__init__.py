# evvt_mj: electric variable valve timing (EVVT) actuator on MuJoCo.
"""evvt_mj: a planetary EVVT actuator after Ren & Zhu (ASME JDSMC 2014) as a MuJoCo
multibody model, its analytic twin, and a simulator.

Data flows one way: :mod:`evvt_mj.params` -> :mod:`evvt_mj.model` ->
:mod:`evvt_mj.simulator` -> :class:`evvt_mj.trajectory.Trajectory` -> analysis.
"""
from . import _gl

_gl.select()                # MUJOCO_GL for headless machines, before mujoco is imported

from .params import EVVTParams  # noqa: E402
from .presets import paper

__all__ = ["EVVTParams", "paper"]
__version__ = "0.1.0"
