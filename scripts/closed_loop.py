"""Headless example: the OCC (42) with the feedforward (37) on the Sec. 4 transition
(a 40 crank-deg retard in three engine cycles) at 1500 rpm, on the MuJoCo plant; print
the cycle-end errors (Table 2's quantity) and draw the run."""

import sys
from pathlib import Path

from controllers import paper_occ_ff
from evvt_mj import run_closed_loop, transition
from evvt_mj.render import figures


def main(out="out/closed_loop.png"):
    run = run_closed_loop(paper_occ_ff(ff_tau_s=0.0), transition(), rpm=1500.0)
    errs = ", ".join(f"{e:+.2f}" for e in run.cycle_end_error_deg)
    print(f"cycle-end errors [crank deg, phase - reference]: {errs}")
    path = figures.phase_tracking(
        {"OCC w/ ff": run}, "OCC (42) + ff (37), 1500 rpm", Path(out), show_measured=True
    )
    print(f"wrote {path}")


if __name__ == "__main__":
    main(*sys.argv[1:])
