"""Speed figure: microseconds per physics step of an open-loop EVVT run (cam load and
governor on, the simulator's own run loop with a 5 ms command period) against bare
``mujoco.mj_step(m, d, nstep=N)`` of the same compiled model without callbacks.

Prints both figures and their ratio (target: <= 1.5).  Not a timed test.
Usage: python scripts/benchmark_step.py [seconds_simulated]
"""

import sys
import time

import mujoco

from evvt_mj import Simulator


def best_of(fn, repeats=5):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(seconds=2.0):
    sim = Simulator()
    m = sim.model
    n = sim.steps_in(seconds)

    def ours():
        sim.reset(phase_deg=20.0)
        sim.run(seconds, command_deg_s=sim.ring_speed_deg_s() + 2.0)

    d = mujoco.MjData(m)

    def bare():
        mujoco.mj_resetDataKeyframe(m, d, 0)
        mujoco.mj_step(m, d, nstep=n)

    t_ours, t_bare = best_of(ours), best_of(bare)
    us_ours, us_bare = 1e6 * t_ours / n, 1e6 * t_bare / n
    print(f"steps per run        : {n} (dt = {m.opt.timestep:g} s, {seconds:g} s simulated)")
    print(
        f"evvt_mj run loop     : {us_ours:.3f} us/step  (cam load + governor callbacks, "
        f"5 ms command period)"
    )
    print(f"bare mj_step(nstep=N): {us_bare:.3f} us/step")
    print(f"ratio                : {us_ours / us_bare:.3f}")
    print(f"real-time factor     : {seconds / t_ours:.1f}x")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 2.0)
