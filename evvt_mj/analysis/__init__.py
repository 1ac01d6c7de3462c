# evvt_mj.analysis: measures of responses and linear systems.
"""Analysis of what a run recorded or a model stands for: step and sinusoid measures
(:mod:`~evvt_mj.analysis.response`: rise, overshoot, settling, fits) and the linear
systems of the paper (:mod:`~evvt_mj.analysis.lti`: transfer functions with
python-control, discretisation, frequency responses).
"""
