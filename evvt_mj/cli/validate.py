# evvt_mj.cli.validate: `evvt validate`, the physics-vs-analytic checks as a table.
"""``evvt validate``: one row per check of :mod:`evvt_mj.validate`; exit 1 if any fails.
``--envelope`` runs the checks at every operating point of
:func:`evvt_mj.validate.envelope_points` instead, each row with its point."""
from __future__ import annotations

import json
import sys

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    v = add("validate", "physics-vs-analytic checks; exit 1 if any fails")
    v.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    v.add_argument("--envelope", action="store_true",
                   help="run the checks across the envelope instead: both presets x gear sets "
                        "30/60/15 and 24/72/24 (3 planets) x 600, 1500, 6000 rpm, each row "
                        "with its operating point (about a minute)")
    v.set_defaults(func=run)


def run(a) -> int:
    from .. import validate
    from ._outputs import Outputs
    outs = Outputs()
    outs.add("--json", a.json)
    outs.check()
    rows = []
    point = f"{'operating point':28s} " if a.envelope else ""
    head = (f"{point}{'check':30s} {'quantity':62s} {'analytic':>12s} {'MuJoCo':>12s} "
            f"{'error':>10s} {'tol':>8s}  verdict")
    print(head)
    print("-" * len(head))

    def show(r):
        rows.append(r)
        where = f"{r.point[:28]:28s} " if a.envelope else ""
        print(f"{where}{r.check:30s} {r.quantity[:62]:62s} {r.analytic:12.6g} {r.mujoco:12.6g} "
              f"{r.error:10.3g} {r.tolerance:8.3g}  {r.verdict}", flush=True)

    if a.envelope:
        for r in validate.envelope_checks():
            show(r)
    else:
        for check in validate.ALL_CHECKS:
            for r in check():
                show(r)
    failed = [r for r in rows if not r.passed]
    print(f"\n{len(rows) - len(failed)} passed, {len(failed)} failed")
    if failed and a.envelope:
        points = sorted({r.point for r in failed})
        print(f"failed at {len(points)} operating point(s): {', '.join(points)}", file=sys.stderr)
    if a.json:
        from ..fileio import atomic_write
        doc = {"rows": [r.as_dict() for r in rows], "passed": not failed,
               "envelope": bool(a.envelope)}
        outs.write({"--json": lambda tmp: atomic_write(tmp, lambda f: json.dump(doc, f, indent=2))})
    return 1 if failed else 0
