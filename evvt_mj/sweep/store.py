# evvt_mj.sweep.store: a sweep's folder: its spec, one line per finished run, the table.
"""The output folder of a sweep, written so that nothing finished is lost.

* ``sweep.json``: the spec's normalised content and fingerprint, written (atomically)
  when the sweep starts; a later sweep into the folder must have the same fingerprint
  (or start over with ``fresh``).
* ``runs.jsonl``: one JSON line per finished run, appended as the run ends, flushed and
  fsync'ed, so a kill loses at most the run in flight.  On resume the lines are read
  back; a torn last line (a kill mid-write), a line of a run the spec does not have and
  a repeated run are dropped, and the file is rewritten without them before anything
  is appended.
* ``results.csv``: one row per run in the spec's order, written atomically at the end
  (:func:`evvt_mj.fileio.atomic_write`): ``run_id``, one column per axis, ``sample``
  and one column per sampled parameter (the value the run used), the metrics
  (:mod:`evvt_mj.sweep.metrics`), ``warnings``, ``status``, ``error``.  Numbers are
  written in their shortest round-tripping form, so the file is the same byte for byte
  whatever executor ran the runs.
"""
from __future__ import annotations

import csv
import json
import os
import shutil
from pathlib import Path

from ..fileio import atomic_write, write_json
from .metrics import METRICS, cycle_end_columns

__all__ = ["SweepStore", "FILES", "result_columns", "result_row", "csv_value"]

#: What a sweep writes into its folder (``fresh`` removes these and nothing else).
FILES = ("sweep.json", "runs.jsonl", "results.csv", "summary.md", "figures")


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
        Remove a previous sweep's files (:data:`FILES`) first, whatever its spec.

    Raises
    ------
    ValueError
        The folder holds a sweep of another spec (and ``fresh`` is not set), or sweep
        files without the ``sweep.json`` that says whose they are.
    """

    def __init__(self, out, spec, fresh: bool = False):
        self.out = Path(out)
        self.spec = spec
        self.out.mkdir(parents=True, exist_ok=True)
        if fresh:
            for name in FILES:
                p = self.out / name
                if p.is_dir():
                    shutil.rmtree(p)
                elif p.exists():
                    p.unlink()
        meta = self.out / "sweep.json"
        if meta.exists():
            try:
                old = json.loads(meta.read_text())
                fp = old["fingerprint"]
            except (OSError, ValueError, KeyError, TypeError):
                raise ValueError(f"--out {self.out}: {meta} is not a sweep's record; use "
                                 "--fresh to start over there, or another folder") from None
            if fp != spec.fingerprint():
                raise ValueError(
                    f"--out {self.out}: holds a sweep of another spec ({old.get('source')!r}, "
                    f"fingerprint {fp[:12]}; this spec {spec.fingerprint()[:12]}, "
                    f"{_difference(old.get('spec'), spec.document())}); rerun with --fresh to "
                    "start over there, or choose another --out")
        elif (self.out / "runs.jsonl").exists():
            raise ValueError(f"--out {self.out}: has runs.jsonl but no sweep.json saying which "
                             "spec it belongs to; use --fresh to start over there, or another folder")
        else:
            write_json(meta, {"fingerprint": spec.fingerprint(), "source": spec.source,
                              "runs": len(spec), "spec": spec.document()})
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
                atomic_write(self.runs_path, lambda f: f.write(b"".join(x + b"\n" for x in kept)),
                             binary=True)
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
    return max((len((rec.get("metrics") or {}).get("cycle_end_errors_deg") or [])
                for rec in records), default=0)


def result_columns(spec, records) -> list[str]:
    """The columns of results.csv for ``spec`` and its ``records``."""
    cols = ["run_id", *spec.axes]
    if spec.samples:
        cols += ["sample", *sorted(spec.distributions)]
    return cols + cycle_end_columns(_n_cycle_ends(records)) + list(METRICS) + [
        "warnings", "status", "error"]


def result_row(spec, run, rec: dict) -> dict:
    """Column -> value of one run (``run`` its RunSpec, ``rec`` its record)."""
    row = {"run_id": run.run_id, **run.point}
    if spec.samples:
        row["sample"] = run.sample
        for name in spec.distributions:
            row[name] = (rec.get("values") or {}).get(name) if name in run.resolved["scale"] \
                else run.sampled.get(name)
    m = rec.get("metrics") or {}
    for c, v in zip(cycle_end_columns(len(m.get("cycle_end_errors_deg") or [])),
                    m.get("cycle_end_errors_deg") or []):
        row[c] = v
    for c in METRICS:
        row[c] = m.get(c)
    row.update(warnings=rec.get("warnings") or None, status=rec.get("status"),
               error=rec.get("error"))
    return row


def _difference(old, new) -> str:
    """Which tables of two spec documents differ (for the refusal message)."""
    if not isinstance(old, dict):
        return "the old spec is unknown"
    diff = [k for k in new if old.get(k) != json.loads(json.dumps(new[k]))]
    return ("changed: " + ", ".join(f"[{k}]" for k in diff)) if diff else "changed"
