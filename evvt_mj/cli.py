# evvt_mj.cli: the `evvt` command line.
"""``evvt``: build, export and validate the EVVT model.

Subcommands:
  model      write the parameterised MJCF (loadable on its own)
  validate   run the physics-vs-analytic checks; exit status 1 if any fails
  simulate   one closed-loop run (controller, reference, sensor, plant) to JSON/CSV/PNG
  reproduce  the paper's studies (sim-study: Sec. 4, Tables 2-3, Figs. 6-7)
"""
from __future__ import annotations

import argparse
import json
import sys

__all__ = ["main"]


def _gear_args(p: argparse.ArgumentParser):
    g = p.add_argument_group("gears (Table 1 defaults)")
    g.add_argument("--sun-teeth", type=int, help="sun teeth ns [-] (default 30)")
    g.add_argument("--ring-teeth", type=int, help="ring teeth nr [-] (default 60)")
    g.add_argument("--planet-teeth", type=int, help="planet teeth np [-] (default 15)")
    g.add_argument("--planets", type=int, help="number of planets N [-] (default 3)")
    g.add_argument("--module", type=float, help="gear module [m] (default 1.5e-3)")
    o = p.add_argument_group("oil")
    o.add_argument("--oil", help="oil grade (default 5W-20)")
    o.add_argument("--oil-temp", type=float, help="oil temperature [deg C] (default 25)")
    s = p.add_argument_group("solver")
    s.add_argument("--dt", type=float, help="physics timestep [s] (default 2.5e-5)")
    p.add_argument("--no-teeth", action="store_true", help="omit the visual teeth")


def _params(a):
    from .params import paper
    kw = {}
    for opt, key in (("sun_teeth", "gears__sun_teeth"), ("ring_teeth", "gears__ring_teeth"),
                     ("planet_teeth", "gears__planet_teeth"), ("planets", "gears__n_planets"),
                     ("module", "gears__module"), ("oil", "oil__grade"),
                     ("oil_temp", "oil__temperature_c"), ("dt", "solver__timestep")):
        v = getattr(a, opt, None)
        if v is not None:
            kw[key] = v
    return paper(**kw)


def _cmd_model(a) -> int:
    from .model import export_model
    path = export_model(a.export, _params(a), teeth=not a.no_teeth)
    print(f"wrote {path}")
    return 0


def _cmd_validate(a) -> int:
    from . import validate
    rows = []
    head = f"{'check':30s} {'quantity':62s} {'analytic':>12s} {'MuJoCo':>12s} {'error':>10s} {'tol':>8s}  verdict"
    print(head)
    print("-" * len(head))
    for check in validate.ALL_CHECKS:
        for r in check():
            rows.append(r)
            print(f"{r.check:30s} {r.quantity[:62]:62s} {r.analytic:12.6g} {r.mujoco:12.6g} "
                  f"{r.error:10.3g} {r.tolerance:8.3g}  {r.verdict}", flush=True)
    failed = [r for r in rows if not r.passed]
    print(f"\n{len(rows) - len(failed)} passed, {len(failed)} failed")
    if a.json:
        from .fileio import atomic_write
        doc = {"rows": [r.as_dict() for r in rows], "passed": not failed}
        path = atomic_write(a.json, lambda f: json.dump(doc, f, indent=2))
        print(f"wrote {path}")
    return 1 if failed else 0


REFERENCES = ("transition", "bench-transition", "step", "square", "sine")


def _reference(a):
    from . import references as R
    amp, centre = a.amplitude, a.centre
    if a.reference == "transition":
        return R.transition(initial_deg=42.5 if centre is None else centre,
                            change_deg=-40.0 if amp is None else amp)
    if a.reference == "bench-transition":
        return R.bench_transition(initial_deg=5.0 if centre is None else centre,
                                  change_deg=20.0 if amp is None else amp)
    if a.reference == "step":
        return R.Step(initial_deg=10.0 if centre is None else centre,
                      amplitude_deg=20.0 if amp is None else amp)
    kw = {"frequency_hz": a.frequency, "period_cycles": None} if a.frequency else {}
    cls = R.Square if a.reference == "square" else R.Sine
    return cls(initial_deg=20.0 if centre is None else centre,
               amplitude_deg=10.0 if amp is None else amp, **kw)


def _controller(a):
    from controllers import presets
    kw = {}
    if a.controller in ("pdff", "occ"):
        kw["ff_tau_s"] = a.ff_tau
    return presets.make(a.controller, **kw)


def _cmd_simulate(a) -> int:
    from .closedloop import run_closed_loop
    from .fileio import atomic_write
    p = _params(a)
    p = p.replace(cam__enabled=not a.no_cam_load, sensor__slots=a.samples_per_cycle,
                  sensor__offset_deg=a.sensor_offset, sensor__noise_deg=a.noise,
                  sensor__seed=a.seed)
    ref = _reference(a)
    ctl = _controller(a)
    if a.controller in ("p-bench", "occ-bench"):
        print("evvt simulate: warning: (59)/(60) were designed for the bench plant (56), not for "
              "the simulation plant (40) of this preset; they may not be stable on it",
              file=sys.stderr)
    try:
        run = run_closed_loop(ctl, ref, p, rpm=a.rpm, plant=a.plant, duration_s=a.duration)
    except FloatingPointError as e:
        print(f"evvt simulate: {e}", file=sys.stderr)
        return 1
    doc = run.to_dict()
    doc["controller_name"] = a.controller
    doc["samples_per_cycle"] = a.samples_per_cycle
    doc["units"] = {"t": "s", "reference_deg": "crank deg", "phase_deg": "crank deg",
                    "measured_deg": "crank deg", "command": "deg/s carrier speed",
                    "cycle_end_error_deg": "crank deg, phase - reference"}
    atomic_write(a.json, lambda f: json.dump(doc, f))
    print(f"wrote {a.json}")
    if a.csv:
        print(f"wrote {run.trajectory.to_csv(a.csv)}")
    if a.plot:
        from . import figures
        print(f"wrote {figures.phase_tracking({a.controller: run}, f'{a.controller}, {a.reference}, {a.rpm:g} rpm, {a.samples_per_cycle} samples/cycle ({a.plant})', a.plot, show_measured=True)}")
    errs = ", ".join(f"{e:+.2f}" for e in run.cycle_end_error_deg)
    print(f"cycle-end errors [crank deg, phase - reference]: {errs}")
    return 0


def _cmd_reproduce(a) -> int:
    if a.study == "sim-study":
        from .simstudy import reproduce
        log = (lambda *x, **k: None) if a.quiet else (lambda m: print(m, flush=True))
        res = reproduce(a.out, plant=a.plant, log=log)
        r = res["rms_difference_deg"]
        print(f"RMS difference to the paper: Table 2 {r['table2']:.2f} deg, Table 3 {r['table3']:.2f} deg")
        return 0
    raise ValueError(f"study = {a.study!r}: must be sim-study")


def _positive_float(x):
    v = float(x)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"{x!r}: must be > 0")
    return v


def _positive_int(x):
    v = int(x)
    if v < 1:
        raise argparse.ArgumentTypeError(f"{x!r}: must be an integer >= 1")
    return v


class _Parser(argparse.ArgumentParser):
    def error(self, message):           # one line, exit status 2, no traceback
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="evvt", description="EVVT actuator on MuJoCo (Ren & Zhu, JDSMC 2014).")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    m = sub.add_parser("model", help="write the parameterised MJCF (loadable on its own)")
    _gear_args(m)
    m.add_argument("--export", required=True, metavar="PATH", help="output .xml path")
    m.set_defaults(func=_cmd_model)
    v = sub.add_parser("validate", help="physics-vs-analytic checks; exit 1 if any fails")
    v.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    v.set_defaults(func=_cmd_validate)

    from controllers.presets import PRESETS
    s = sub.add_parser("simulate", help="one closed-loop run to JSON (and CSV, PNG)",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    s.add_argument("--controller", choices=sorted(PRESETS), default="occ",
                   help="pd = 7+0.03s (39); pdff = 1+0.005s + ff (37); occ = (42) + ff; "
                        "p-bench (60) / occ-bench (59) [bench units x 6000 deg/s per 1000 rpm]; "
                        "none = ring speed only")
    s.add_argument("--rpm", type=_positive_float, default=1500.0, help="engine speed [rpm]")
    s.add_argument("--samples-per-cycle", type=_positive_int, default=4,
                   help="cam sensor slots = phase measurements per engine cycle")
    s.add_argument("--reference", choices=REFERENCES, default="transition",
                   help="phase reference, defined in crank angle and engine cycles")
    s.add_argument("--amplitude", type=float, help="reference change / step / half-swing "
                   "[crank deg] (default -40 transition, +20 bench-transition and step, 10 square/sine)")
    s.add_argument("--centre", type=float, help="reference initial or centre phase [crank deg]")
    s.add_argument("--frequency", type=_positive_float,
                   help="square/sine frequency [Hz] (default: sine 1 Hz, square 25 cycles)")
    s.add_argument("--plant", choices=("mujoco", "analytic"), default="mujoco",
                   help="MuJoCo model or the analytic twin (40) + Gm path")
    s.add_argument("--no-cam-load", action="store_true", help="turn the cam torque off")
    s.add_argument("--ff-tau", type=float, default=0.0,
                   help="feedforward derivative filter (38) time constant [s]; the paper prints "
                        "0.05, the sim-study default reading is 0 (see its report)")
    s.add_argument("--sensor-offset", type=float, default=0.0,
                   help="crank deg after the start at which the first slot passes")
    s.add_argument("--noise", type=float, default=0.0, help="sensor noise std [crank deg]")
    s.add_argument("--seed", type=int, default=0, help="sensor noise seed")
    s.add_argument("--oil", help="oil grade (default 5W-20)")
    s.add_argument("--oil-temp", type=float, help="oil temperature [deg C] (default 25)")
    s.add_argument("--duration", type=_positive_float,
                   help="run length [s] (default: 1 cycle hold + 4 cycles)")
    s.add_argument("--json", required=True, metavar="PATH", help="write the run as JSON")
    s.add_argument("--csv", metavar="PATH", help="also write every column as CSV")
    s.add_argument("--plot", metavar="PATH", help="also draw phase vs reference (PNG/SVG/PDF)")
    s.set_defaults(func=_cmd_simulate)

    r = sub.add_parser("reproduce", help="reproduce a study of the paper into a folder")
    r.add_argument("study", choices=("sim-study",), help="sim-study: Sec. 4, Tables 2-3, Figs. 6-7")
    r.add_argument("--out", required=True, metavar="DIR", help="output folder")
    r.add_argument("--plant", choices=("mujoco", "analytic"), default="mujoco")
    r.add_argument("--quiet", action="store_true", help="no progress lines")
    r.set_defaults(func=_cmd_reproduce)
    return p


def main(argv: list[str] | None = None) -> int:
    a = build_parser().parse_args(argv)
    try:
        return a.func(a)
    except ValueError as e:              # bad parameter values: one line, status 2
        print(f"evvt {a.cmd}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
