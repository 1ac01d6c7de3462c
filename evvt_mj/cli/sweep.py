# evvt_mj.cli.sweep: `evvt sweep`, a calibration map or Monte Carlo from a TOML spec.
"""``evvt sweep SPEC.toml --out DIR``: every run of the spec (:mod:`evvt_mj.sweep`) on
local processes (default), serially (``--workers 1``) or on dask (``--scheduler``,
``--dask-local``), into ``DIR``: ``runs.jsonl`` (a line per run as it ends),
``results.csv``, ``summary.md`` and ``figures/``.  A rerun resumes; ``--fresh`` starts
over, removing the sweep's own files and nothing else.  One sweep at a time runs in a
folder (a lock file, ``.evvt.lock``); a spec of more than ``--max-runs`` runs (100,000)
is refused before anything is built.  Exit 0 when every run is ok, 1 when any failed
(one line; their errors are in results.csv), 2 for a bad spec or option, a refused
folder or size; nothing is written then."""

from __future__ import annotations

import sys

from ._common import positive_int

#: ``--max-runs``' default (:data:`evvt_mj.sweep.driver.MAX_RUNS`, kept equal by a test:
#: this module does not import the driver to build its parser).
MAX_RUNS = 100_000

__all__ = ["add_parser", "run"]


def add_parser(add) -> None:
    s = add(
        "sweep",
        "a grid and/or Monte Carlo of closed-loop runs from a TOML spec, "
        "resumable, on local processes or dask",
        description="Run every closed-loop run of a sweep spec (TOML: [base] preset and "
        "parameters by dotted name as in `evvt params --dump`, [run] "
        "`evvt simulate`'s options by flag name without dashes, [axes] a grid, "
        "optional [monte_carlo] samples and [report]; see "
        "examples/sweeps/ and evvt_mj.sweep.spec) into --out DIR. A rerun "
        "into DIR skips the finished runs.",
    )
    s.add_argument("spec", metavar="SPEC.toml", help="the sweep spec")
    s.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="folder for runs.jsonl, results.csv, summary.md, figures/",
    )
    g = s.add_mutually_exclusive_group()
    g.add_argument(
        "--workers",
        type=positive_int,
        metavar="N",
        help="local worker processes (default: the cores; 1 runs serially in this process)",
    )
    g.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a running dask.distributed scheduler (e.g. tcp://host:8786); needs "
        "the cluster extra (pip install 'evvt-mj[cluster]')",
    )
    g.add_argument(
        "--dask-local",
        type=positive_int,
        metavar="N",
        help="start a dask LocalCluster of N worker processes (one thread each)",
    )
    s.add_argument(
        "--fresh",
        action="store_true",
        help="start over: remove a previous sweep's files from DIR (sweep.json, "
        "runs.jsonl, results.csv, summary.md, the figures a sweep draws, by "
        "name) and nothing else; refused if DIR holds other files, unless "
        "--keep-other-files",
    )
    s.add_argument(
        "--keep-other-files",
        action="store_true",
        help="with --fresh: DIR may hold files no sweep writes; leave them",
    )
    s.add_argument(
        "--max-runs",
        type=positive_int,
        default=MAX_RUNS,
        metavar="N",
        help="refuse a spec of more runs than N, before anything is built (a "
        "typo in an axis); the refusal estimates the time and disk it "
        "would take",
    )
    s.add_argument("--no-figures", action="store_true", help="skip the figures (matplotlib)")
    s.add_argument("--quiet", action="store_true", help="no progress bar, no lines but errors")
    s.set_defaults(func=run)


def _clock(s: float) -> str:
    m, s = divmod(int(round(s)), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def run(a) -> int:
    import os

    from ..sweep.blas import BLAS_ENV

    if "numpy" not in sys.modules:  # one BLAS thread here too (the serial path)
        os.environ.update(BLAS_ENV)
    from ..progress import Bar
    from ..sweep.driver import check_size, run_sweep
    from ..sweep.executors import make_executor
    from ..sweep.spec import load_spec
    from ._outputs import Outputs

    spec = load_spec(a.spec)
    if a.keep_other_files and not a.fresh:
        raise ValueError(
            "--keep-other-files: only with --fresh (a sweep without it removes nothing)"
        )
    outs = Outputs()
    outs.add("--out", a.out, folder=True)
    outs.check()
    ex = make_executor(a.workers, a.scheduler, a.dask_local)
    check_size(spec, a.max_runs, ex.workers or 1, f"on {ex.describe()}")
    n = len(spec)
    if not a.quiet:
        print(
            f"evvt sweep: {n} runs ({spec.n_points} grid point{'s' if spec.n_points != 1 else ''}"
            + (f" x {spec.samples} samples" if spec.samples else "")
            + f") on {ex.describe()}"
        )
    bar = Bar("sweep", total=n, quiet=a.quiet)
    last = [-1]

    def progress(done, total, failures, eta_s):
        note = f"failures {failures}" + ("" if eta_s is None else f", ETA {_clock(eta_s)}")
        bar.update(done, total, note=note)
        if not bar.enabled and not a.quiet:
            step = max(1, total // 10)
            if done // step != last[0] // step or done == total:
                last[0] = done
                print(f"  [{done}/{total}] {note}", flush=True)

    try:
        res = run_sweep(
            spec,
            a.out,
            executor=ex,
            fresh=a.fresh,
            progress=progress,
            figures=not a.no_figures,
            max_runs=None,  # checked above
            keep_others=a.keep_other_files,
            say=None if a.quiet else print,
        )
    except ValueError:
        bar.close()
        raise
    except RuntimeError as e:
        bar.close()
        print(f"evvt sweep: error: {' '.join(str(e).split())}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        bar.close()
        print(
            "evvt sweep: interrupted; the finished runs are in runs.jsonl (rerun to resume)",
            file=sys.stderr,
        )
        return 130
    bar.close()
    if not a.quiet:
        if res.resumed:
            print(f"resumed: {res.resumed} runs were already done, ran {res.ran}")
        print(f"ran {res.ran} runs in {res.seconds:.1f} s" if res.ran else "nothing left to run")
        for k in ("results", "runs", "summary"):
            print(f"wrote {res.paths[k]}")
        if res.paths.get("figures"):
            print(f"wrote {len(res.paths['figures'])} figures in {res.out / 'figures'}")
    if res.failures:
        print(
            f"evvt sweep: {res.failures} of {res.total} runs did not finish ok ("
            + ", ".join(f"{v} {k}" for k, v in sorted(res.status.items()) if k != "ok")
            + f"; status and error in {res.paths['results']})",
            file=sys.stderr,
        )
        return 1
    return 0
