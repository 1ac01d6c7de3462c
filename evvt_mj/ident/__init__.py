# evvt_mj.ident: identification of the EVVT loop (Sec. 6-7.1, Table 5): PRBS, q-Markov COVER, eq. (44).
"""Identification after Ren & Zhu (2014), Sec. 6-7.1: the package's public names.

* :mod:`evvt_mj.ident.prbs` - m-sequences and the inverse PRBS, eqs. (45)-(52);
* :mod:`evvt_mj.ident.cover` - least-squares Markov parameters, covariance parameters,
  the q-Markov COVER realisation (53)-(54), balanced truncation and the indirect
  closed-loop identification (43)-(44);
* :mod:`evvt_mj.ident.experiment` - the closed-loop identification experiment of Table 5.

Every public name is importable from here (``from evvt_mj.ident import identify``).
Only numpy, scipy and python-control are imported (the experiment's simulations import
MuJoCo when they run).
"""
from .cover import (SV_FLOOR, TRANSIENTS, QMarkovResult, balanced_truncation,
                    covariance_parameters, identify, indirect_closed_loop, markov_from_data,
                    markov_from_periodic, markov_parameters, output_covariance, qmarkov_cover,
                    select_order)
from .experiment import (ID_AMPLITUDE_DEG, ID_CENTRE_DEG, ID_KP, ID_MARKOV_OUTPUT, ID_ORDER,
                         SAMPLE_S, Experiment, Identified, d2c_tustin, describe_tf, design_plant,
                         identify_experiment, prbs_reference, run_experiment)
from .prbs import TAPS, circular_autocorrelation, inverse_prbs, m_sequence

__all__ = [
    # prbs
    "TAPS", "m_sequence", "inverse_prbs", "circular_autocorrelation",
    # q-Markov COVER, eqs. (43)-(44), (53)-(54)
    "QMarkovResult", "markov_from_data", "markov_from_periodic", "markov_parameters",
    "covariance_parameters", "output_covariance", "select_order", "qmarkov_cover",
    "identify", "balanced_truncation", "indirect_closed_loop", "SV_FLOOR", "TRANSIENTS",
    # the Table 5 experiment
    "ID_KP", "ID_AMPLITUDE_DEG", "ID_CENTRE_DEG", "ID_ORDER", "SAMPLE_S", "ID_MARKOV_OUTPUT",
    "Experiment", "Identified", "prbs_reference", "run_experiment",
    "identify_experiment", "d2c_tustin", "design_plant", "describe_tf",
]
