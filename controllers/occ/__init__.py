# controllers.occ: output covariance constraint (OCC) control design by LQG iteration.
"""Output covariance constraint (OCC) synthesis, continuous or discrete time (Sec. 3.1).

For the plant x' = A x + B u + D wp, performance outputs y = Cy x, measurements
z = M x + v (white noises; discrete time by the plant's ``dt``), :func:`occ_design`
finds the controller that minimises the control cost trace(R U) subject to the output
variance bounds Y_ii <= ybar_i (Zhu, Rotea & Skelton 1997) by iterating LQG designs;
it re-derives the paper's OCC controllers (42) and (59).

* :mod:`controllers.occ.lqgdesign` - :func:`lqg` (the LQG controller for an output
  weight Q), :func:`closed_loop_covariance`; the plant, the sign convention (every
  controller returned maps the error e = r - z to u) and the units;
* :mod:`controllers.occ.design` - :func:`occ_design`, :class:`OCCResult`,
  :class:`OCCError` and the iteration's constants;
* :mod:`controllers.occ._problem` - the input validation (private).

Every public name is importable from here (``from controllers.occ import occ_design``).
Depends on numpy and python-control only, never on MuJoCo or ``evvt_mj``.
"""

from .design import DEFAULT_EXPONENT, Q_MAX_FACTOR, STATUSES, OCCError, OCCResult, occ_design
from .lqgdesign import ClosedLoopCovariance, LQGDesign, closed_loop_covariance, lqg

__all__ = [
    "LQGDesign",
    "ClosedLoopCovariance",
    "OCCResult",
    "OCCError",
    "lqg",
    "closed_loop_covariance",
    "occ_design",
    "DEFAULT_EXPONENT",
    "Q_MAX_FACTOR",
    "STATUSES",
]
