# evvt_mj.studies.simstudy: the paper's simulation study (Sec. 4, Tables 2-3, Figs. 6-7).
"""Reproduce Sec. 4: the 40 crank-deg retard in three engine cycles, tracked by the three
controllers of Table 2 (PD 7 + 0.03 s; PD 1 + 0.005 s with feedforward (37)-(38); OCC (42)
with feedforward) at 1500 and 2000 rpm with 4 cam-phase samples per cycle, and at
2000 rpm with 8 and 16 (Table 3); error = phase - reference at the end of each engine
cycle after the transition starts.

The paper leaves some of its simulation unstated (Sec. 4).  A :class:`Reading`
fixes those choices; :data:`DEFAULT` is the best-supported one (see :data:`READINGS` and
the report's "Which reading" section for the evidence), :data:`AS_PRINTED` takes every
printed value literally.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from controllers.registry import REGISTRY

from ..fileio import atomic_write
from ..params.groups import EVVTParams
from ..params.presets import paper
from ..sim.closedloop import run_closed_loop
from ..sim.references import transition

__all__ = [
    "TABLE2",
    "TABLE3",
    "CELLS",
    "CONTROLLERS",
    "Reading",
    "DEFAULT",
    "AS_PRINTED",
    "READINGS",
    "make_controller",
    "run_cells",
    "rms_difference",
    "claims",
    "reproduce",
]

CONTROLLERS = ("pd", "pdff", "occ")
#: Their labels in the tables and figures (the registry's: PD, PD w/ ff, OCC w/ ff).
LABELS = {c: REGISTRY[c].label for c in CONTROLLERS}

#: Table 2 (4 samples/cycle): (rpm, samples) -> controller -> errors at the end of cycles 1-4 [crank deg]
TABLE2 = {
    (1500, 4): {
        "pd": (2.6, 1.8, 0.8, 0.0),
        "pdff": (0.1, -1.0, -1.3, -0.8),
        "occ": (0.3, -0.6, -0.8, -0.5),
    },
    (2000, 4): {
        "pd": (2.5, 1.7, 1.0, -0.2),
        "pdff": (0.1, -1.2, -1.1, -1.3),
        "occ": (0.4, -0.7, -0.6, -0.9),
    },
}
#: Table 3 (2000 rpm, 8 and 16 samples/cycle), same layout.
TABLE3 = {
    (2000, 8): {
        "pd": (2.2, 1.5, 0.8, 0.2),
        "pdff": (0.4, -0.5, -1.0, -0.6),
        "occ": (0.7, 0.0, -0.5, -0.4),
    },
    (2000, 16): {
        "pd": (2.2, 1.5, 0.7, 0.0),
        "pdff": (0.6, -0.2, -0.6, -0.5),
        "occ": (0.9, 0.4, -0.2, -0.1),
    },
}
PAPER = {**TABLE2, **TABLE3}
CELLS = tuple(PAPER)


@dataclass(frozen=True)
class Reading:
    """One reading of what the paper left unstated.

    Parameters
    ----------
    name : str
    ff_tau_s : float
        Time constant of the reference-derivative filter (38) [s]; 0.05 as printed, 0 =
        unfiltered backward difference of the sampled reference.
    cam_load : bool
        Cam torque of Fig. 5 on (our estimated magnitudes) or off.
    sensor_offset : float
        Alignment of the slot events: fraction of the slot pitch after the transition
        start at which the first slot passes [-].
    pd_on : {'error', 'measurement'}
        What the PD's derivative acts on.
    pd_gain : float
        Factor on both PD gains of the "PD" column (a diagnosis, not a reading: 1 = (39)).
    note : str
        One line for the report.
    """

    name: str
    ff_tau_s: float = 0.0
    cam_load: bool = True
    sensor_offset: float = 0.0
    pd_on: str = "error"
    pd_gain: float = 1.0
    note: str = ""

    def params(self, slots: int, base: EVVTParams | None = None) -> EVVTParams:
        b = paper() if base is None else base
        return b.replace(
            cam__enabled=self.cam_load,
            sensor__slots=int(slots),
            sensor__offset_deg=self.sensor_offset * 720.0 / slots,
        )


AS_PRINTED = Reading(
    "as printed", ff_tau_s=0.05, note="every printed value literally: (38) with tau = 50 ms"
)
DEFAULT = Reading(
    "default",
    ff_tau_s=0.0,
    note="(38)'s derivative without its 50 ms lag (backward difference at 5 ms)",
)
READINGS = (
    AS_PRINTED,
    DEFAULT,
    replace(
        DEFAULT,
        name="default, tau = 5 ms",
        ff_tau_s=0.005,
        note="(38) with a 10 times shorter filter",
    ),
    replace(DEFAULT, name="default, no cam load", cam_load=False, note="cam torque off"),
    replace(
        DEFAULT,
        name="default, sensor at half pitch",
        sensor_offset=0.5,
        note="first slot half a slot pitch after the transition start",
    ),
    replace(
        DEFAULT,
        name="default, PD derivative on measurement",
        pd_on="measurement",
        note="derivative of -measurement instead of the error",
    ),
    replace(
        DEFAULT,
        name="diagnosis: PD column gain x 2",
        pd_gain=2.0,
        note="both PD gains of the 'PD' column doubled (not adopted: contradicts (39))",
    ),
)


def make_controller(name: str, reading: Reading = DEFAULT):
    """The Table 2 column ``name`` ('pd', 'pdff', 'occ') under ``reading``."""
    from controllers import presets

    if name == "pd":
        return presets.paper_pd(
            kp=presets.PAPER_PD_KP * reading.pd_gain,
            kd=presets.PAPER_PD_KD * reading.pd_gain,
            on=reading.pd_on,
        )
    if name == "pdff":
        return presets.paper_pd_ff(on=reading.pd_on, ff_tau_s=reading.ff_tau_s)
    if name == "occ":
        return presets.paper_occ_ff(ff_tau_s=reading.ff_tau_s)
    raise ValueError(f"controller = {name!r}: must be one of {list(CONTROLLERS)}")


def run_cells(
    reading: Reading = DEFAULT,
    plant: str = "mujoco",
    cells=CELLS,
    base: EVVTParams | None = None,
    keep_runs: bool = False,
    controllers=CONTROLLERS,
):
    """Errors at the end of cycles 1-4 [crank deg] of every (rpm, samples, controller)
    (``controllers``: the columns to run, default all three).

    Returns ``{(rpm, samples, controller): ndarray(4)}`` and, with ``keep_runs``, also
    the runs themselves in a second dict."""
    out, runs = {}, {}
    for rpm, n in cells:
        p = reading.params(n, base)
        for c in controllers:
            run = run_closed_loop(
                make_controller(c, reading), transition(), p, rpm=rpm, plant=plant, cycles=4
            )
            out[(rpm, n, c)] = run.cycle_end_error_deg
            if keep_runs:
                runs[(rpm, n, c)] = run
    return (out, runs) if keep_runs else out


def rms_difference(ours: dict, cells=CELLS, controllers=CONTROLLERS) -> float:
    """RMS of ours - paper over the given cells and controllers [crank deg]."""
    d = [
        np.asarray(ours[(r, n, c)]) - np.asarray(PAPER[(r, n)][c])
        for r, n in cells
        for c in controllers
    ]
    return float(np.sqrt(np.mean(np.square(d))))


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def claims(res: dict) -> list[dict]:
    """The paper's Sec. 4 claims, tested on a result dict (ours or the paper's).

    Each: the claim, the rule we apply, the numbers (for results.json), ``numbers_text``
    (the same numbers as a sentence with their meaning and unit, for the report) and held
    (bool).  Every number is an RMS of cycle-end errors [crank deg] unless named."""

    def err(r, n, c):
        return np.asarray(res[(r, n, c)])

    out = []
    overall = {c: _rms(np.concatenate([err(r, n, c) for r, n in CELLS])) for c in CONTROLLERS}
    out.append(
        {
            "claim": "OCC w/ ff has the lowest overall tracking error",
            "rule": "RMS over all 16 cycle-end errors of Tables 2-3 lowest for OCC w/ ff",
            "numbers": {LABELS[c]: round(v, 3) for c, v in overall.items()},
            "numbers_text": "RMS [crank deg]: "
            + ", ".join(f"{LABELS[c]} {v:.3f}" for c, v in overall.items()),
            "held": bool(min(overall, key=overall.get) == "occ"),
        }
    )
    grow = {c: (_rms(err(1500, 4, c)), _rms(err(2000, 4, c))) for c in CONTROLLERS}
    out.append(
        {
            "claim": "tracking error grows from 1500 to 2000 rpm",
            "rule": "RMS of the 4 cycle-end errors larger at 2000 than at 1500 rpm, for every controller",
            "numbers": {LABELS[c]: [round(a, 3), round(b, 3)] for c, (a, b) in grow.items()},
            "numbers_text": "RMS [crank deg] at 1500 -> 2000 rpm: "
            + ", ".join(f"{LABELS[c]} {a:.3f} -> {b:.3f}" for c, (a, b) in grow.items()),
            "held": bool(all(b > a for a, b in grow.values())),
        }
    )
    rate = {c: [_rms(err(2000, n, c)) for n in (4, 8, 16)] for c in CONTROLLERS}
    helps = all(v[1] < v[0] for v in rate.values())
    barely = all(abs(v[1] - v[2]) <= 0.5 * abs(v[0] - v[1]) for v in rate.values())
    out.append(
        {
            "claim": "8 samples per cycle reduce the error, 16 barely more",
            "rule": "at 2000 rpm RMS(8) < RMS(4), and |RMS(8) - RMS(16)| <= 0.5 |RMS(4) - RMS(8)|, every controller",
            "numbers": {LABELS[c]: [round(x, 3) for x in v] for c, v in rate.items()},
            "numbers_text": "RMS [crank deg] at 2000 rpm with 4 / 8 / 16 samples per "
            "cycle: "
            + ", ".join(
                f"{LABELS[c]} " + " / ".join(f"{x:.3f}" for x in v) for c, v in rate.items()
            ),
            "held": bool(helps and barely),
        }
    )
    occ = rate["occ"]
    out.append(
        {
            "claim": "4 samples per cycle are enough for OCC w/ ff",
            "rule": "OCC w/ ff at 2000 rpm: RMS(4) - RMS(16) <= 0.3 crank deg and every |error| <= 1 deg at 4 samples",
            "numbers": {
                "RMS 4/8/16": [round(x, 3) for x in occ],
                "max |error| at 4": round(float(np.max(np.abs(err(2000, 4, "occ")))), 3),
            },
            "numbers_text": "OCC w/ ff at 2000 rpm: RMS [crank deg] with 4 / 8 / 16 "
            "samples per cycle " + " / ".join(f"{x:.3f}" for x in occ) + "; max |error| with 4: "
            f"{float(np.max(np.abs(err(2000, 4, 'occ')))):.3f} crank deg",
            "held": bool(occ[0] - occ[2] <= 0.3 and np.max(np.abs(err(2000, 4, "occ"))) <= 1.0),
        }
    )
    return out


def _paper_result():
    return {(r, n, c): np.asarray(v[c]) for (r, n), v in PAPER.items() for c in CONTROLLERS}


def reproduce(
    out_dir, plant: str = "mujoco", evidence_plant: str = "analytic", log=print, formats=("png",)
) -> dict:
    """Run the study and write ``report.md``, ``results.json``, ``fig6.png`` and
    ``fig7.png`` into ``out_dir``: the tables on ``plant`` with :data:`DEFAULT`, the
    evidence for every reading of :data:`READINGS` on ``evidence_plant``.  ``formats``:
    the figures' formats ("png", "svg", "pdf"; ``results["figures"]`` names the files of
    the first).  Returns the results dict (also written as results.json)."""
    from ..render import figures

    formats = figures.check_formats(formats)
    t_start = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    log(f"sim-study: {len(CELLS) * len(CONTROLLERS)} runs on the {plant} plant (default reading)")
    ours, runs = run_cells(DEFAULT, plant=plant, keep_runs=True)
    log(f"sim-study: evidence, {len(READINGS)} readings on the {evidence_plant} plant")
    evidence = []
    for rd in READINGS:
        res = (
            ours
            if (rd == DEFAULT and evidence_plant == plant)
            else run_cells(rd, plant=evidence_plant)
        )
        evidence.append(
            {
                "reading": asdict(rd),
                "results": res,
                "rms": {
                    "all": rms_difference(res),
                    "table2": rms_difference(res, cells=tuple(TABLE2)),
                    "table3": rms_difference(res, cells=tuple(TABLE3)),
                    **{c: rms_difference(res, controllers=(c,)) for c in CONTROLLERS},
                },
            }
        )
    figs = {}
    for rpm, fig in ((1500, "fig6"), (2000, "fig7")):
        figs[fig] = figures.phase_tracking(
            {LABELS[c]: runs[(rpm, 4, c)] for c in CONTROLLERS},
            f"Fig. {6 if rpm == 1500 else 7}: 40 deg retard in 3 cycles, {rpm} rpm, "
            f"4 samples/cycle ({plant} plant, default reading)",
            [out / f"{fig}.{ext}" for ext in formats],
        ).name
    ours_claims, paper_claims = claims(ours), claims(_paper_result())
    results = {
        "plant": plant,
        "evidence_plant": evidence_plant,
        "default_reading": asdict(DEFAULT),
        "cells": [
            {
                "rpm": r,
                "samples_per_cycle": n,
                "controller": c,
                "cycle": i + 1,
                "paper_deg": PAPER[(r, n)][c][i],
                "ours_deg": round(float(ours[(r, n, c)][i]), 4),
                "difference_deg": round(float(ours[(r, n, c)][i]) - PAPER[(r, n)][c][i], 4),
            }
            for r, n in CELLS
            for c in CONTROLLERS
            for i in range(4)
        ],
        "rms_difference_deg": {
            "table2": rms_difference(ours, cells=tuple(TABLE2)),
            "table3": rms_difference(ours, cells=tuple(TABLE3)),
            "all": rms_difference(ours),
            **{c: rms_difference(ours, controllers=(c,)) for c in CONTROLLERS},
        },
        "claims": ours_claims,
        "paper_claims": paper_claims,
        "evidence": [{"reading": e["reading"], "rms_difference_deg": e["rms"]} for e in evidence],
        "figures": list(figs.values()),
        "params": DEFAULT.params(4).as_dict(),
    }
    results["elapsed_s"] = round(time.perf_counter() - t_start, 2)
    atomic_write(out / "results.json", lambda f: json.dump(results, f, indent=2))
    atomic_write(out / "report.md", lambda f: f.write(_report(results, ours, evidence)))
    log(f"sim-study: wrote {out / 'report.md'} ({results['elapsed_s']} s)")
    return results


def _table_md(ours, cells):
    head = ["rpm", "samples", "cycle"]
    for c in CONTROLLERS:
        head += [f"{LABELS[c]} paper", "ours", "diff"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r, n in cells:
        for i in range(4):
            row = [str(r), str(n), str(i + 1)]
            for c in CONTROLLERS:
                pv, ov = PAPER[(r, n)][c][i], float(ours[(r, n, c)][i])
                row += [f"{pv:+.1f}", f"{ov:+.2f}", f"{ov - pv:+.2f}"]
            lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def _report(res, ours, evidence) -> str:
    rd = res["default_reading"]
    rms = res["rms_difference_deg"]
    L = []
    L.append("# Simulation study (Sec. 4): Tables 2-3, Figs. 6-7\n")
    L.append(
        f"Plant: **{res['plant']}** (the MuJoCo model with the paper preset unless stated); "
        f"runs took {res['elapsed_s']} s in all.  Error = phase - reference at the end of each "
        "engine cycle after the transition starts [crank deg], the paper's sign (positive: the "
        "phase lags the retard).\n"
    )
    L.append("## Set-up\n")
    L.append(
        "- Reference: 42.5 -> 2.5 crank deg, 20, 13.33 and 6.67 deg in cycles 1-3 "
        "(`evvt_mj.sim.references.transition`), after one engine cycle of hold.\n"
        "- Plant: (33)-(35) on the MuJoCo model (paper preset), cam torque of Fig. 5 with our "
        "estimated magnitudes (1 N m friction, 2.5 N m lobe sinusoid, 2 N m preload steps, "
        "4 cylinders, intake and exhaust) unless the reading turns it off.\n"
        "- Controller every 5 ms, zero-order hold; cam phase measured when a slot of the "
        "4/8/16-slot disc passes (an event in camshaft angle, found inside the physics step), "
        "quantised to 1/64 deg.\n"
        f"- Controllers: PD = 7 + 0.03 s (39) + ring speed; PD w/ ff = 1 + 0.005 s (39) + (37); "
        f"OCC w/ ff = (42) + (37); all discretised with Tustin at 5 ms; PD derivative "
        f"on the {rd['pd_on']}, filter pole at twice the control rate (= backward difference).\n"
    )
    L.append(
        f"- **Assumed (the default reading):** {rd['note']}; cam load "
        f"{'on' if rd['cam_load'] else 'off'}; first slot "
        f"{rd['sensor_offset']:g} of a slot pitch after the transition start.\n"
    )
    L.append("## Table 2 (4 samples/cycle) and Table 3 (2000 rpm, 8 and 16 samples/cycle)\n")
    L.append(_table_md(ours, CELLS))
    L.append("")
    L.append(
        f"RMS difference to the paper: **Table 2 {rms['table2']:.2f} deg, Table 3 "
        f"{rms['table3']:.2f} deg** (all cells {rms['all']:.2f}; by column: PD {rms['pd']:.2f}, "
        f"PD w/ ff {rms['pdff']:.2f}, OCC w/ ff {rms['occ']:.2f}).\n"
    )
    L.append("## The paper's claims, by our numbers\n")
    L.append("| claim | rule | ours | held (ours) | held (paper's own numbers) |")
    L.append("|---|---|---|---|---|")
    for a, b in zip(res["claims"], res["paper_claims"]):
        L.append(
            f"| {a['claim']} | {a['rule']} | {a['numbers_text']} | "
            f"{'held' if a['held'] else 'NOT held'} | {'held' if b['held'] else 'NOT held'} |"
        )
    L.append("")
    L.append(f"## Which reading: the evidence ({res['evidence_plant']} plant)\n")
    L.append(
        "Each row changes one unstated choice; RMS difference to the paper's cells [crank deg].\n"
    )
    L.append("| reading | what changes | Table 2 | Table 3 | PD | PD w/ ff | OCC w/ ff | all |")
    L.append("|---|---|---|---|---|---|---|---|")
    for e in evidence:
        r, m = e["reading"], e["rms"]
        L.append(
            f"| {r['name']} | {r['note']} | {m['table2']:.2f} | {m['table3']:.2f} | {m['pd']:.2f} | "
            f"{m['pdff']:.2f} | {m['occ']:.2f} | {m['all']:.2f} |"
        )
    L.append("")
    L.append(_findings(ours, evidence))
    L.append("## Figures\n")
    f6, f7 = res["figures"]
    L.append(f"![Fig. 6]({f6})\n\n![Fig. 7]({f7})\n")
    return "\n".join(L) + "\n"


def _findings(ours, evidence) -> str:
    """The evidence section, its numbers taken from this run."""
    ev = {e["reading"]["name"]: e for e in evidence}
    lit, dflt = ev[AS_PRINTED.name], ev[DEFAULT.name]
    lit1 = (lit["results"][(1500, 4, "pdff")][0], lit["results"][(1500, 4, "occ")][0])
    spread = max(
        abs(e["rms"]["all"] - dflt["rms"]["all"])
        for n, e in ev.items()
        if n in ("default, no cam load", "default, sensor at half pitch")
    )
    pd15, pd20, pd16 = (
        float(ours[k][0]) for k in ((1500, 4, "pd"), (2000, 4, "pd"), (2000, 16, "pd"))
    )
    x2 = ev["diagnosis: PD column gain x 2"]["rms"]["pd"]
    return f"""### What the evidence says

- **The feedforward filter (38) decides the two feedforward columns.**  Taken as printed,
  s/(0.05 s + 1) lags the reference slope by 50 ms, most of an 80 ms engine cycle, and
  neither the low-gain PD 1 + 0.005 s nor the OCC makes up the missing phase: cycle 1
  ends at {lit1[0]:+.1f} and {lit1[1]:+.1f} deg (1500 rpm) against the paper's +0.1 and +0.3.
  The paper's numbers need a feedforward that follows the slope within a few
  milliseconds.  Without the lag (backward difference of the sampled reference) the RMS
  difference of those two columns falls from {lit["rms"]["pdff"]:.2f} / {lit["rms"]["occ"]:.2f}
  to {dflt["rms"]["pdff"]:.2f} / {dflt["rms"]["occ"]:.2f} deg; that is the default.
- **The sensor phase and the cam load are second order:** each moves the overall RMS
  by at most {spread:.2f} deg.  The cam load stays on by default (the paper describes it
  for this study).
- **The PD column is not explained by any candidate.**  With 4 samples per cycle the
  controller acts on a stale measurement; for a retard a stale measurement reads
  above the true phase, so the loop pushes further and the true error falls below the
  continuous-time slope/(6 x 7) = 5.95 deg: we get {pd15:+.2f} deg at 1500 rpm against the
  paper's +2.6.  But the same mechanism makes our PD error grow with the slope and with
  the sampling rate ({pd20:+.2f} deg at 2000 rpm, {pd16:+.2f} deg with 16 samples per cycle),
  while the paper's PD stays at +2.2 to +2.6 everywhere.  Errors that flat need a
  higher PD loop velocity constant than 6 x 7 = 42 /s: as a diagnosis only, doubling
  both PD gains brings the PD column's RMS difference from {dflt["rms"]["pd"]:.2f} to
  {x2:.2f} deg (last row of the evidence table).  Nothing printed supports
  such a gain, so it is not adopted; the PD column remains the largest difference.
"""
