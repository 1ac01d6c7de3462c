"""Headless example: the Table 5 closed-loop identification on the bench preset, with a
shorter PRBS (order 11 by default, 20 s; Table 5 uses 13), and the identified poles
beside the preset's own (eq. (44), q-Markov COVER)."""

import sys

import numpy as np

from controllers import DEG_S_PER_BENCH_UNIT
from evvt_mj import bench
from evvt_mj.ident.experiment import identify_experiment, run_experiment
from evvt_mj.physics import analytic


def main(prbs_order="11", rpm="1500"):
    exp = run_experiment(bench(), float(rpm), order=int(prbs_order))
    ident = identify_experiment(exp, order=4)
    own = analytic.plant(bench()) * DEG_S_PER_BENCH_UNIT
    fmt = lambda z: ", ".join(f"{p.real:.3g}{p.imag:+.3g}j" for p in sorted(z, key=abs))  # noqa: E731
    print(
        f"{exp.duration_s:.1f} s of data, {len(exp.y)} output samples every "
        f"{exp.output_sample_s * 1e3:.0f} ms, {ident.n_markov} Markov parameters"
    )
    print(f"identified poles [1/s]: {fmt(np.roots(ident.plant.den[0][0]))}")
    print(f"preset's own poles [1/s]: {fmt(own.poles())}")


if __name__ == "__main__":
    main(*sys.argv[1:])
