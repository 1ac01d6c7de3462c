"""Headless example: simulate a short phase advance and animate it offscreen (GIF or
MP4), in the ring's frame so the phase is visible as the sun marker's angle."""

import sys

from evvt_mj import Simulator, paper
from evvt_mj.render.animation import animate


def main(out="out/advance.gif"):
    sim = Simulator(paper())
    sim.reset(phase_deg=10.0, rpm=1500.0)
    tr = sim.run(0.3, command_deg_s=sim.ring_speed_deg_s() + 20.0)
    res = animate(tr, out, width=320, height=240, fps=20.0, slowmo=3.0)
    print(f"wrote {res.path}: {res.frames} frames, {res.render_ms_per_frame:.1f} ms per frame")


if __name__ == "__main__":
    main(*sys.argv[1:])
