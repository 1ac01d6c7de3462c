# controllers.occ: output covariance constraint (OCC) control design by LQG iteration.
"""Output covariance constraint (OCC) synthesis (Sec. 3.1): the package's public names."""
from .design import (DEFAULT_EXPONENT, Q_MAX_FACTOR, STATUSES, ClosedLoopCovariance, LQGDesign,
                     OCCError, OCCResult, closed_loop_covariance, lqg, occ_design)

__all__ = ["LQGDesign", "ClosedLoopCovariance", "OCCResult", "OCCError", "lqg",
           "closed_loop_covariance", "occ_design", "DEFAULT_EXPONENT", "Q_MAX_FACTOR", "STATUSES"]
