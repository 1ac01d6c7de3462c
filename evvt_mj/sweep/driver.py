# evvt_mj.sweep.driver: run a sweep into a folder, resuming what is already there.
"""The sweep driver: spec -> runs -> executor -> ``runs.jsonl`` line by line ->
``results.csv``, ``summary.md`` and figures.  See :mod:`evvt_mj.sweep`."""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from .spec import SweepSpec, load_spec
from .store import SweepStore

__all__ = ["SweepResult", "run_sweep"]


@dataclass
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    out : Path
    total : int
        Runs in the spec.
    resumed : int
        Runs already finished in the folder (skipped).
    ran : int
        Runs run now.
    status : dict
        Status -> count over every run (``ok``, ``failed``, ``invalid``).
    seconds : float
        Wall time of the runs run now [s].
    records : dict
        run_id -> record of every finished run.
    paths : dict
        ``results``, ``runs``, ``summary``, ``figures``.
    """

    out: Path
    total: int
    resumed: int
    ran: int
    status: dict
    seconds: float
    records: dict = field(repr=False, default_factory=dict)
    paths: dict = field(default_factory=dict)

    @property
    def failures(self) -> int:
        return sum(v for k, v in self.status.items() if k != "ok")


def run_sweep(spec, out, executor=None, fresh: bool = False, progress=None,
              figures: bool = True) -> SweepResult:
    """Run every run of ``spec`` not yet finished in ``out``.

    Parameters
    ----------
    spec : SweepSpec, path or mapping
        A checked spec, or what :func:`~evvt_mj.sweep.spec.load_spec` reads.
    out : path
        The sweep's folder (:mod:`evvt_mj.sweep.store`).
    executor : optional
        :class:`~evvt_mj.sweep.executors.Serial` (the default),
        :class:`~evvt_mj.sweep.executors.LocalProcesses` or
        :class:`~evvt_mj.sweep.executors.Dask`.
    fresh : bool
        Start over: remove a previous sweep's files from ``out``.
    progress : callable, optional
        ``progress(done, total, failures, eta_s)`` after every finished run (and once
        before the first, with the runs already done); ``eta_s`` None until a run of
        this session has finished.
    figures : bool
        Draw the figures (matplotlib) besides summary.md.

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        A bad spec, or ``out`` holds a sweep of another spec.
    """
    from .executors import Serial
    spec = spec if isinstance(spec, SweepSpec) else load_spec(spec)
    ex = Serial() if executor is None else executor
    runs = spec.runs()
    store = SweepStore(out, spec, fresh=fresh)
    records = store.load(r.run_id for r in runs)
    by_id = {r.run_id: r for r in runs}
    todo = [r for r in runs if r.run_id not in records]
    failures = sum(1 for rec in records.values() if rec.get("status") != "ok")
    resumed = len(records)
    if progress:
        progress(resumed, len(runs), failures, None)
    t0 = time.perf_counter()
    try:
        for k, rec in enumerate(ex.map(r.task() for r in todo)):
            r = by_id[rec["run_id"]]
            full = {"run_id": r.run_id, "index": r.index, "point": r.point, "sample": r.sample,
                    "sampled": r.sampled, **{k2: v for k2, v in rec.items() if k2 != "run_id"}}
            store.append(full)
            records[r.run_id] = full
            if full["status"] != "ok":
                failures += 1
            if progress:
                el = time.perf_counter() - t0
                progress(len(records), len(runs), failures, el / (k + 1) * (len(todo) - k - 1))
    finally:
        store.close()
    seconds = time.perf_counter() - t0
    paths = {"runs": store.runs_path, "results": store.write_results(runs, records)}
    from .report import write_report
    rep = write_report(store.out, spec, runs, records, executor=ex.describe(), seconds=seconds,
                       figures=figures, ran=len(todo))
    paths.update(rep)
    status: dict = {}
    for rec in records.values():
        status[rec["status"]] = status.get(rec["status"], 0) + 1
    return SweepResult(store.out, len(runs), resumed, len(todo), status, seconds, records, paths)
