# evvt_mj.sweep.runs: one run of a sweep, a pure function of its resolved spec.
"""One run of a sweep (:func:`run_one`): the run that ``evvt simulate`` would make of the
same options (:func:`evvt_mj.sim.runs.setup_run`), its metrics
(:mod:`evvt_mj.sim.metrics`), and a record that says how it ended; nothing is raised for
a bad run.  Executors (:mod:`evvt_mj.sweep.executors`) map it over a sweep's tasks."""

from __future__ import annotations

import time

from ..sim.runs import RUN_OPTIONS, setup_run

__all__ = ["run_one"]


def _table(params: dict) -> dict:
    """``{"group.field": value}`` -> ``{group: {field: value}}``."""
    out: dict = {}
    for key, v in params.items():
        g, f = key.split(".", 1)
        out.setdefault(g, {})[f] = v
    return out


def _one_line(e) -> str:
    return " ".join(str(e).split())


def run_one(spec: dict) -> dict:
    """One run of a sweep: a pure function of its resolved spec.

    Parameters
    ----------
    spec : dict
        ``run_id``; ``preset`` (or None); ``params``: dotted parameter name -> value,
        used as a parameter file's values; ``scale``: dotted name -> factor applied to
        the value the run would otherwise have (a relative Monte Carlo sample); ``run``:
        run option (flag name without dashes) -> value.

    Returns
    -------
    dict
        ``run_id``; ``status``: ``"ok"``, ``"failed"`` (the simulation raised
        :class:`~evvt_mj.sim.health.SimulationError` or a floating-point error) or
        ``"invalid"`` (the parameters or options were rejected); ``error`` (one line or
        None); ``metrics`` (:func:`evvt_mj.sim.metrics.run_metrics`, None unless ok);
        ``values``: the value each scaled parameter took; ``warnings``; ``seconds``
        (wall time, not part of the result).  Nothing is raised for a bad run.
    """
    from ..fileio import json_safe

    t0 = time.perf_counter()
    out = {
        "run_id": spec["run_id"],
        "status": "ok",
        "error": None,
        "metrics": None,
        "values": {},
        "warnings": [],
    }
    try:
        from ..sim.closedloop import run_closed_loop
        from ..sim.health import SimulationError
        from ..sim.metrics import run_metrics

        options = {RUN_OPTIONS[k][0]: v for k, v in spec.get("run", {}).items()}
        s = setup_run(
            options, spec.get("preset"), table=_table(spec.get("params", {})), source="sweep"
        )
        scale = spec.get("scale") or {}
        if scale:
            kw = {}
            for key, factor in sorted(scale.items()):
                g, f = key.split(".", 1)
                kw[f"{g}__{f}"] = getattr(getattr(s.params, g), f) * factor
            s.params = s.params.replace(**kw)
            out["values"] = {k.replace("__", "."): v for k, v in kw.items()}
        out["warnings"] = list(s.warnings)
    except ValueError as e:
        out.update(status="invalid", error=_one_line(e))
    else:
        try:
            run = run_closed_loop(
                s.controller, s.reference, s.params, rpm=s.rpm, plant=s.plant, duration_s=s.duration
            )
        except (SimulationError, FloatingPointError) as e:
            out.update(status="failed", error=_one_line(e))
        except ValueError as e:
            out.update(status="invalid", error=_one_line(e))
        else:
            out["metrics"] = run_metrics(run, s.reference)
            out["warnings"] += run.health_warnings()
    out = json_safe(out)
    out["seconds"] = time.perf_counter() - t0
    return out
