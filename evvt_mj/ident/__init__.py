# evvt_mj.ident: identification (Sec. 6-7.1, Table 5): PRBS, q-Markov COVER (53)-(54), eq. (44).
"""Identification after Ren & Zhu (2014), Sec. 6-7.1: the package's public names.

Pipeline (all discrete time, sample period ``dt`` [s], the fast input grid):

1. :func:`markov_from_data` - least-squares Markov parameters, also multirate (output
   sampled more slowly than the input); :func:`markov_from_periodic` - the correlation
   estimate for a periodic m-sequence / inverse PRBS input (:mod:`evvt_mj.ident.markov`);
2. :func:`covariance_parameters` - R_i = sum_j H(i+j) W H(j)' (:mod:`evvt_mj.ident.markov`);
3. :func:`qmarkov_cover` - the q-Markov COVER realisation, eqs. (53)-(54)
   (:mod:`evvt_mj.ident.cover`);
4. :func:`identify` - 1 + 3 in one call (:mod:`evvt_mj.ident.cover`);
5. :func:`indirect_closed_loop` - eq. (44): the plant G = H (I - H)^-1 K^-1 from the
   identified closed loop H of eq. (43), reduced by :func:`balanced_truncation`
   (:mod:`evvt_mj.ident.reduction`).

Apart from the pipeline, :func:`linearize` takes u -> phase from the MuJoCo model itself
by finite differences of its step map and :func:`compare_with_plant` holds it against
eq. (40) (:mod:`evvt_mj.ident.linearize`).

The excitation is :mod:`evvt_mj.ident.prbs` (m-sequences, the inverse PRBS of eqs.
(45)-(52)); the Table 5 experiment on the MuJoCo model is :mod:`evvt_mj.ident.experiment`.

Every public name is importable from here (``from evvt_mj.ident import identify``).
Importing the package does not import MuJoCo (q-Markov and PRBS need numpy, scipy and
python-control only; the experiment's simulations import MuJoCo when they run).
"""

from .cover import SV_FLOOR, QMarkovResult, identify, qmarkov_cover, select_order
from .experiment import (
    ID_AMPLITUDE_DEG,
    ID_CENTRE_DEG,
    ID_KP,
    ID_MARKOV_OUTPUT,
    ID_ORDER,
    SAMPLE_S,
    Experiment,
    Identified,
    check_rpm,
    d2c_tustin,
    describe_tf,
    design_plant,
    identify_at,
    identify_experiment,
    markov_output_count,
    prbs_length_s,
    prbs_reference,
    run_experiment,
)
from .linearize import (
    BAR_DB,
    BAR_DEG,
    FD_STEPS,
    Comparison,
    LinearModel,
    analytic_discrete,
    compare_with_plant,
    comparison_omega,
    continuous_poles,
    discrete_response,
    integrator_gain,
    linearize,
)
from .markov import (
    TRANSIENTS,
    covariance_parameters,
    markov_from_data,
    markov_from_periodic,
    markov_parameters,
    output_covariance,
)
from .prbs import TAPS, circular_autocorrelation, inverse_prbs, m_sequence
from .reduction import balanced_truncation, indirect_closed_loop

__all__ = [
    # prbs
    "TAPS",
    "m_sequence",
    "inverse_prbs",
    "circular_autocorrelation",
    # markov: Markov and covariance parameters
    "markov_from_data",
    "markov_from_periodic",
    "markov_parameters",
    "covariance_parameters",
    "output_covariance",
    "TRANSIENTS",
    # cover: q-Markov COVER, eqs. (53)-(54)
    "QMarkovResult",
    "select_order",
    "qmarkov_cover",
    "identify",
    "SV_FLOOR",
    # reduction: eq. (44) and balanced truncation
    "balanced_truncation",
    "indirect_closed_loop",
    # the Table 5 experiment
    "ID_KP",
    "ID_AMPLITUDE_DEG",
    "ID_CENTRE_DEG",
    "ID_ORDER",
    "SAMPLE_S",
    "ID_MARKOV_OUTPUT",
    "Experiment",
    "Identified",
    "prbs_reference",
    "run_experiment",
    "identify_experiment",
    "d2c_tustin",
    "design_plant",
    "describe_tf",
    "prbs_length_s",
    "check_rpm",
    "markov_output_count",
    "identify_at",
    # linearize: the MuJoCo model's own u -> phase linearisation against eq. (40)
    "linearize",
    "LinearModel",
    "Comparison",
    "compare_with_plant",
    "analytic_discrete",
    "comparison_omega",
    "discrete_response",
    "continuous_poles",
    "integrator_gain",
    "FD_STEPS",
    "BAR_DB",
    "BAR_DEG",
]
