# evvt_mj.cli.validate: `evvt validate`, the physics-vs-analytic checks as a table.
"""``evvt validate``: one row per check of :mod:`evvt_mj.validate`; exit 1 if any fails."""
from __future__ import annotations

import json

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    v = add("validate", "physics-vs-analytic checks; exit 1 if any fails")
    v.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    v.set_defaults(func=run)


def run(a) -> int:
    from .. import validate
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
        from ..fileio import atomic_write
        doc = {"rows": [r.as_dict() for r in rows], "passed": not failed}
        path = atomic_write(a.json, lambda f: json.dump(doc, f, indent=2))
        print(f"wrote {path}")
    return 1 if failed else 0
