# evvt_mj.sweep.store: a sweep's folder: its spec, one line per finished run, the table.
"""The output folder of a sweep, written so that nothing finished is lost.

* ``sweep.json``: the spec's normalised content and fingerprint, written (atomically)
  when the sweep starts; a later sweep into the folder must have the same fingerprint
  (or start over with ``fresh``).  A new sweep is refused in a folder that holds any of
  the files below without a ``sweep.json`` (they would be overwritten: not a sweep's).
* ``runs.jsonl``: one JSON line per finished run, appended as the run ends, flushed and
  fsync'ed, so a kill loses at most the run in flight.  On resume the lines are read
  back; a torn last line (a kill mid-write), a line of a run the spec does not have and
  a repeated run are dropped, and the file is rewritten without them before anything
  is appended.
* ``results.csv``: one row per run in the spec's order, written atomically at the end
  (:func:`evvt_mj.fileio.atomic_write`): ``run_id``, one column per axis, ``sample``
  and one column per sampled parameter (the value the run used), the metrics
  (:mod:`evvt_mj.sim.metrics`), ``warnings``, ``status``, ``error``.  Numbers are
  written in their shortest round-tripping form, so the file is the same byte for byte
  whatever executor ran the runs.
* ``summary.md`` and ``figures/KIND_METRIC.png`` (:mod:`evvt_mj.sweep.report`; KIND
  ``heatmap``, ``lines`` or ``hist``, METRIC one of :data:`~evvt_mj.sim.metrics.METRICS`
  or ``cycle_end_error_K_deg``), and ``.evvt.lock`` (:class:`evvt_mj.fileio.FolderLock`).

``fresh`` removes exactly these, by name (and a temporary file of one of them that a
kill left behind), never a file it does not know: a folder that holds others is refused
with their names (:func:`sweep_files`), unless ``keep_others`` says to leave them.
"""

from __future__ import annotations

import csv
import json
import os
import re
from pathlib import Path

from ..fileio import FolderLock, atomic_write, temp_target, write_json
from ..sim.metrics import METRICS, cycle_end_columns

__all__ = [
    "SweepStore",
    "FILES",
    "FIGURES",
    "FIGURE_KINDS",
    "sweep_files",
    "result_columns",
    "result_row",
    "csv_value",
]

#: The files a sweep writes at the top of its folder.
FILES = ("sweep.json", "runs.jsonl", "results.csv", "summary.md")
#: The folder of its figures.
FIGURES = "figures"
#: The kinds of figure (:mod:`evvt_mj.sweep.report`): ``figures/KIND_METRIC.png``.
FIGURE_KINDS = ("heatmap", "lines", "hist")
_CYCLE_END = re.compile(r"cycle_end_error_[0-9]+_deg")


def _is_figure(name: str) -> bool:
    stem, dot, ext = name.rpartition(".")
    kind, _, metric = stem.partition("_")
    return (
        dot == "."
        and ext == "png"
        and kind in FIGURE_KINDS
        and (metric in METRICS or _CYCLE_END.fullmatch(metric) is not None)
    )


def _is_own(name: str, own) -> bool:
    """``name`` is one of ``own`` (a predicate) or a temporary file of one of them."""
    return own(temp_target(name) or name)


def sweep_files(out) -> tuple[list[Path], list[Path]]:
    """(the files of a sweep in folder ``out``, every other file or folder in it), each
    sorted; the lock file is neither (it is never removed).  A sweep's file is one of
    :data:`FILES`, ``figures/`` with the figures a sweep draws (by name), or a temporary
    file of one of them (``.NAME.part.XXXXXXXX``, left by a kill)."""
    out = Path(out)
    mine, other = [], []
    if not out.is_dir():
        return mine, other
    for p in sorted(out.iterdir()):
        if p.name == FolderLock.NAME:
            continue
        if p.name == FIGURES and p.is_dir() and not p.is_symlink():
            for q in sorted(p.iterdir()):
                (mine if q.is_file() and _is_own(q.name, _is_figure) else other).append(q)
            continue
        (mine if p.is_file() and _is_own(p.name, FILES.__contains__) else other).append(p)
    return mine, other


def _names(paths, out: Path, most: int = 8) -> str:
    names = [str(p.relative_to(out)) + ("/" if p.is_dir() else "") for p in paths]
    more = len(names) - most
    return ", ".join(names[:most]) + (f" and {more} more" if more > 0 else "")


def csv_value(v) -> str:
    """One cell: floats in their shortest round-tripping form, None empty."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return " | ".join(str(x) for x in v)
    return str(v)


class SweepStore:
    """The folder ``out`` of the sweep ``spec`` (:class:`~evvt_mj.sweep.spec.SweepSpec`).

    Parameters
    ----------
    out : path
        Created if missing.
    spec : SweepSpec
    fresh : bool
        Remove a previous sweep's files (:func:`sweep_files`) first, whatever its spec;
        nothing else.
    keep_others : bool
        With ``fresh``: the folder may hold files no sweep writes; they are left as they
        are.  Without it such files refuse ``fresh`` (they may be the user's, in a folder
        named by mistake).

    Raises
    ------
    ValueError
        The folder holds a sweep of another spec (and ``fresh`` is not set), or sweep
        files without the ``sweep.json`` that says whose they are, or ``fresh`` meets
        files that are not a sweep's (and ``keep_others`` is not set).

    Notes
    -----
    The store does not lock the folder: :func:`~evvt_mj.sweep.driver.run_sweep` holds
    its :class:`~evvt_mj.fileio.FolderLock` around it.
    """

    def __init__(self, out, spec, fresh: bool = False, keep_others: bool = False):
        self.out = Path(out)
        self.spec = spec
        self.out.mkdir(parents=True, exist_ok=True)
        mine, other = sweep_files(self.out)
        if fresh:
            if other and not keep_others:
                raise ValueError(
                    f"--out {self.out}: --fresh removes a sweep's files, and this folder also "
                    f"holds {len(other)} that no sweep writes ({_names(other, self.out)}); move "
                    "them, choose another --out, or add --keep-other-files to remove only the "
                    "sweep's files and leave them"
                )
            for p in mine:
                p.unlink()
            fig = self.out / FIGURES
            if fig.is_dir() and not any(fig.iterdir()):
                fig.rmdir()
            mine = []
        meta = self.out / "sweep.json"
        if meta.exists():
            try:
                old = json.loads(meta.read_text())
                fp = old["fingerprint"]
            except (OSError, ValueError, KeyError, TypeError):
                raise ValueError(
                    f"--out {self.out}: {meta} is not a sweep's record; use "
                    "--fresh to start over there, or another folder"
                ) from None
            if fp != spec.fingerprint():
                raise ValueError(
                    f"--out {self.out}: holds a sweep of another spec ({old.get('source')!r}, "
                    f"fingerprint {fp[:12]}; this spec {spec.fingerprint()[:12]}, "
                    f"{_difference(old.get('spec'), spec.document())}); rerun with --fresh to "
                    "start over there, or choose another --out"
                )
        else:
            found = [p for p in mine if temp_target(p.name) is None]
            if found:
                raise ValueError(
                    f"--out {self.out}: has {_names(found, self.out)} but no "
                    "sweep.json saying which spec they belong to; use --fresh to "
                    "start over there, or another folder"
                )
            write_json(
                meta,
                {
                    "fingerprint": spec.fingerprint(),
                    "source": spec.source,
                    "runs": len(spec),
                    "spec": spec.document(),
                },
            )
        self._f = None

    @property
    def runs_path(self) -> Path:
        return self.out / "runs.jsonl"

    def load(self, run_ids) -> dict:
        """The finished runs of ``run_ids`` already in runs.jsonl: run_id -> record
        (the first line of each); rewrites the file without torn, foreign or repeated
        lines."""
        wanted = set(run_ids)
        done: dict = {}
        kept, dropped = [], 0
        if self.runs_path.exists():
            data = self.runs_path.read_bytes()
            for line in data.split(b"\n"):
                if not line.strip():
                    continue
                try:
                    rec = json.loads(line)
                    rid = rec["run_id"]
                except (ValueError, KeyError, TypeError):
                    dropped += 1
                    continue
                if rid not in wanted or rid in done:
                    dropped += 1
                    continue
                done[rid] = rec
                kept.append(line)
            if dropped or (data and not data.endswith(b"\n")):
                atomic_write(
                    self.runs_path,
                    lambda f: f.write(b"".join(x + b"\n" for x in kept)),
                    binary=True,
                )
        self.dropped = dropped
        return done

    def append(self, record: dict) -> None:
        """Append one finished run as a line, flushed to disk before returning."""
        if self._f is None:
            self._f = open(self.runs_path, "a", encoding="utf-8")
        self._f.write(json.dumps(record, allow_nan=False, separators=(",", ":")) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None

    def write_results(self, runs, records: dict) -> Path:
        """results.csv of ``runs`` (the spec's :class:`~evvt_mj.sweep.spec.RunSpec`
        list) from ``records`` (run_id -> record), atomically; runs without a record
        are left out."""
        cols = result_columns(self.spec, records.values())

        def write(f):
            w = csv.writer(f, lineterminator="\n")
            w.writerow(cols)
            for r in runs:
                rec = records.get(r.run_id)
                if rec is not None:
                    row = result_row(self.spec, r, rec)
                    w.writerow([csv_value(row.get(c)) for c in cols])

        return atomic_write(self.out / "results.csv", write)


def _n_cycle_ends(records) -> int:
    return max(
        (len((rec.get("metrics") or {}).get("cycle_end_errors_deg") or []) for rec in records),
        default=0,
    )


def result_columns(spec, records) -> list[str]:
    """The columns of results.csv for ``spec`` and its ``records``."""
    cols = ["run_id", *spec.axes]
    if spec.samples:
        cols += ["sample", *sorted(spec.distributions)]
    return (
        cols
        + cycle_end_columns(_n_cycle_ends(records))
        + list(METRICS)
        + ["warnings", "status", "error"]
    )


def result_row(spec, run, rec: dict) -> dict:
    """Column -> value of one run (``run`` its RunSpec, ``rec`` its record)."""
    row = {"run_id": run.run_id, **run.point}
    if spec.samples:
        row["sample"] = run.sample
        for name in spec.distributions:
            row[name] = (
                (rec.get("values") or {}).get(name)
                if name in run.resolved["scale"]
                else run.sampled.get(name)
            )
    m = rec.get("metrics") or {}
    for c, v in zip(
        cycle_end_columns(len(m.get("cycle_end_errors_deg") or [])),
        m.get("cycle_end_errors_deg") or [],
    ):
        row[c] = v
    for c in METRICS:
        row[c] = m.get(c)
    row.update(
        warnings=rec.get("warnings") or None, status=rec.get("status"), error=rec.get("error")
    )
    return row


def _difference(old, new) -> str:
    """Which tables of two spec documents differ (for the refusal message)."""
    if not isinstance(old, dict):
        return "the old spec is unknown"
    diff = [k for k in new if old.get(k) != json.loads(json.dumps(new[k]))]
    return ("changed: " + ", ".join(f"[{k}]" for k in diff)) if diff else "changed"
