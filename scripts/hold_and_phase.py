"""Headless example: hold the phase, then advance it by commanding the carrier 2 deg/s
faster than the ring for one second; print the phase and save the trajectory."""

import sys
from pathlib import Path

from evvt_mj import Simulator, paper


def main(out="out/hold_and_phase.csv"):
    sim = Simulator(paper())
    sim.reset(phase_deg=10.0, rpm=1500.0)
    ring = sim.ring_speed_deg_s()
    tr = sim.run(1.0, command_deg_s=lambda t, s: ring if t < 0.2 else ring + 2.0)
    print(
        f"phase: {tr.phase_deg[0]:.3f} -> {tr.phase_deg[-1]:.3f} crank deg "
        f"(eq. (36) with an ideal speed loop: 6 x 2 x 0.8 = 9.6 deg; the governor (35) "
        f"gives about 93 % of a speed step at once and the rest over seconds, and the "
        f"cam load drags)"
    )
    path = tr.to_csv(Path(out))
    print(f"wrote {path}")


if __name__ == "__main__":
    main(*sys.argv[1:])
