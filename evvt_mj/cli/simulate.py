# evvt_mj.cli.simulate: `evvt simulate`, one closed-loop run to JSON, CSV, NPZ and a plot.
"""``evvt simulate``: one run of :func:`evvt_mj.closedloop.run_closed_loop` with the run
options of :mod:`evvt_mj.cli._run`, written as JSON (and CSV, NPZ, PNG)."""
from __future__ import annotations

import json

from ._run import health_line, run_args, simulate_run

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    s = add("simulate", "one closed-loop run to JSON (and CSV, NPZ, PNG)")
    run_args(s)
    o = s.add_argument_group("output")
    o.add_argument("--json", required=True, metavar="PATH", help="write the run as JSON")
    o.add_argument("--csv", metavar="PATH", help="also write every column as CSV")
    o.add_argument("--npz", metavar="PATH",
                   help="also write the trajectory as .npz (its meta holds the parameters: "
                        "`evvt animate --from PATH` replays it)")
    o.add_argument("--plot", metavar="PATH", help="also draw phase vs reference (PNG/SVG/PDF)")
    s.set_defaults(func=run)


def run(a) -> int:
    from ..fileio import atomic_write
    s, result = simulate_run(a, "simulate")
    if result is None:
        return 1
    doc = result.to_dict()
    doc["units"] = {"t": "s", "reference_deg": "crank deg", "phase_deg": "crank deg",
                    "measured_deg": "crank deg", "command": "deg/s (carrier speed)",
                    "cycle_end_error_deg": "crank deg, phase - reference"}
    atomic_write(a.json, lambda f: json.dump(doc, f))
    print(f"wrote {a.json}")
    if a.csv:
        print(f"wrote {result.trajectory.to_csv(a.csv)}")
    if a.npz:
        print(f"wrote {result.trajectory.to_npz(a.npz)}")
    if a.plot:
        from ..render import figures
        title = (f"{a.controller}, {a.reference}, {s.rpm:g} rpm, {s.params.sensor.slots} "
                 f"samples/cycle ({s.preset} preset, {s.plant})")
        print(f"wrote {figures.phase_tracking({a.controller: result}, title, a.plot, show_measured=True)}")
    errs = ", ".join(f"{e:+.2f}" for e in result.cycle_end_error_deg)
    print(f"cycle-end errors [crank deg, phase - reference]: {errs}")
    print(health_line(result.health))
    return 0
