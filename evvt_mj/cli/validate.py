# evvt_mj.cli.validate: `evvt validate`, the physics-vs-analytic checks as a table.
"""``evvt validate``: one row per check of :mod:`evvt_mj.validate`; exit 1 if any fails.
``--envelope`` runs the checks at every operating point of
:func:`evvt_mj.validate.envelope_points` instead, each row with its point.  Columns: the
reference and model values in the row's unit, the error (kind ``abs``: in that unit; ``rel``:
divided by the row's scale) and its tolerance, the verdict, and what the row compares."""

from __future__ import annotations

import json
import sys

__all__ = ["add_parser", "run", "format_row", "header", "ERROR_NOTE"]


def add_parser(add) -> None:
    v = add("validate", "physics-vs-analytic checks; exit 1 if any fails")
    v.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    v.add_argument(
        "--markdown",
        metavar="PATH",
        help="also write the rows as a Markdown table (for the docs and reports)",
    )
    v.add_argument(
        "--envelope",
        action="store_true",
        help="run the checks across the envelope instead: both presets x gear sets "
        "30/60/15 and 24/72/24 (3 planets) x 600, 1500, 6000 rpm, each row "
        "with its operating point (about a minute)",
    )
    v.set_defaults(func=run)


#: How the table's error column is computed, printed under it.
ERROR_NOTE = (
    "error: abs = |model - reference| in the row's unit, against a tolerance in that "
    "unit;\n       rel = |model - reference| / scale, dimensionless; the scale is the "
    "reference unless the quantity names another."
)


def format_row(r, envelope: bool = False) -> str:
    """One table line of a :class:`evvt_mj.validate.Row`."""
    where = f"{r.point[:28]:28s} " if envelope else ""
    return (
        f"{where}{r.check:28s} {r.reference:12.6g} {r.model:12.6g} {r.unit:11s} "
        f"{r.error:10.3g} {r.tolerance:8.3g} {r.kind:4s} {r.verdict:7s} {r.quantity}"
    )


def header(envelope: bool = False) -> str:
    point = f"{'operating point':28s} " if envelope else ""
    return (
        f"{point}{'check':28s} {'reference':>12s} {'model':>12s} {'unit':11s} "
        f"{'error':>10s} {'tol':>8s} {'kind':4s} {'verdict':7s} quantity"
    )


def run(a) -> int:
    from .. import validate
    from ._outputs import Outputs

    outs = Outputs()
    outs.add("--json", a.json)
    outs.add("--markdown", a.markdown)
    outs.check()
    rows = []
    head = header(a.envelope)
    print(head)
    print("-" * len(head))

    def show(r):
        rows.append(r)
        print(format_row(r, a.envelope), flush=True)

    if a.envelope:
        for r in validate.envelope_checks():
            show(r)
    else:
        for check in validate.ALL_CHECKS:
            for r in check():
                show(r)
    failed = [r for r in rows if not r.passed]
    print("-" * len(head))
    print(ERROR_NOTE)
    print(f"\n{len(rows) - len(failed)} passed, {len(failed)} failed")
    if failed and a.envelope:
        points = sorted({r.point for r in failed})
        print(f"failed at {len(points)} operating point(s): {', '.join(points)}", file=sys.stderr)
    from ..fileio import atomic_write

    writers = {}
    if a.json:
        doc = {
            "rows": [r.as_dict() for r in rows],
            "passed": not failed,
            "envelope": bool(a.envelope),
        }
        writers["--json"] = lambda tmp: atomic_write(tmp, lambda f: json.dump(doc, f, indent=2))
    if a.markdown:
        from ..params.groups import SolverParams

        what = "the envelope" if a.envelope else "the default operating point"
        text = (
            validate.rows_markdown(rows)
            + "\n"
            + (
                f"`evvt validate{' --envelope' if a.envelope else ''}`, {what}, default physics "
                f"step {SolverParams().timestep:g} s.  " + " ".join(ERROR_NOTE.split()) + "\n"
            )
        )
        writers["--markdown"] = lambda tmp: atomic_write(tmp, lambda f: f.write(text))
    if writers:
        outs.write(writers)
    return 1 if failed else 0
