# evvt_mj.cli: the `evvt` command line.
"""``evvt``: build, export and validate the EVVT model.

Subcommands:
  model     write the parameterised MJCF (loadable on its own)
  validate  run the physics-vs-analytic checks; exit status 1 if any fails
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
