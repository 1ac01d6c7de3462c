"""Headless example: OCC synthesis (Sec. 3.1) from plant (40) with the weights (41) and
the output bound that reproduces (42); print the controller and how close it is."""

import sys

import numpy as np

from controllers.occ import occ_design
from evvt_mj.studies.occstudy import PAPER_WEIGHTS, bode_difference, paper_plant_40, paper_target_tf


def main(ybar="5.027"):
    res = occ_design(paper_plant_40(), float(ybar), **PAPER_WEIGHTS)
    print(
        f"{res.status} after {res.iterations} iterations: q = {float(res.q[0]):.4g}, "
        f"Y = {float(res.Y[0]):.4g} crank deg^2"
    )
    num = np.squeeze(res.controller_tf.num[0][0])
    den = np.squeeze(res.controller_tf.den[0][0])
    print("K(s) num:", np.array2string(num, precision=4))
    print("K(s) den:", np.array2string(den, precision=4))
    d = bode_difference(res.controller_tf, paper_target_tf())
    print(f"largest difference to (42) over 0.1-1000 rad/s: {d[0]:.3f} dB, {d[1]:.2f} deg")


if __name__ == "__main__":
    main(*sys.argv[1:])
