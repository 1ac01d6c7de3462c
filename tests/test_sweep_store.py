"""A sweep's folder (evvt_mj.sweep.store, driver): nothing finished is lost, nothing is
counted twice, a changed spec is refused."""

from __future__ import annotations

import csv
import json

import pytest

from evvt_mj.sweep.driver import run_sweep
from evvt_mj.sweep.spec import load_spec
from evvt_mj.sweep.store import SweepStore, sweep_files

SPEC = {
    "base": {"preset": "paper"},
    "run": {"controller": "occ", "duration": 0.05},
    "axes": {"rpm": [1500, 3000, 6000]},
}


def rec(r, **kw):
    return {
        "run_id": r.run_id,
        "index": r.index,
        "point": r.point,
        "status": "ok",
        "error": None,
        "metrics": {
            "cycle_end_errors_deg": [0.5 * r.index],
            "rise_s": None,
            "final_error_deg": float(r.index),
        },
        "values": {},
        "warnings": [],
        **kw,
    }


def test_resume_drops_torn_foreign_and_repeated_lines(tmp_path):
    spec = load_spec(SPEC)
    runs = spec.runs()
    st = SweepStore(tmp_path, spec)
    st.append(rec(runs[0]))
    st.append(rec(runs[1]))
    st.close()
    with open(st.runs_path, "a") as f:
        f.write(json.dumps(rec(runs[0], status="failed")) + "\n")  # repeated
        f.write(json.dumps({"run_id": "0123456789abcdef", "status": "ok"}) + "\n")  # foreign
        f.write(json.dumps(rec(runs[2]))[:40])  # torn by a kill
    st = SweepStore(tmp_path, spec)
    done = st.load(r.run_id for r in runs)
    assert set(done) == {runs[0].run_id, runs[1].run_id} and done[runs[0].run_id]["status"] == "ok"
    assert st.dropped == 3
    lines = st.runs_path.read_text().splitlines()
    assert len(lines) == 2 and all(json.loads(x) for x in lines)  # rewritten clean
    st.append(rec(runs[2]))
    st.close()
    assert len(SweepStore(tmp_path, spec).load(r.run_id for r in runs)) == 3


def test_results_csv_one_row_per_run_in_spec_order(tmp_path):
    spec = load_spec(
        {**SPEC, "monte_carlo": {"samples": 2, "seed": 3, "motor.resistance": {"rel": 0.05}}}
    )
    runs = spec.runs()
    st = SweepStore(tmp_path, spec)
    records = {
        r.run_id: rec(r, values={"motor.resistance": 1e-3 + r.index}) for r in reversed(runs)
    }
    records[runs[1].run_id].update(
        status="invalid", error="motor.resistance = -1: bad", metrics=None
    )
    rows = list(csv.DictReader(open(st.write_results(runs, records))))
    assert [r["run_id"] for r in rows] == [r.run_id for r in runs]
    assert list(rows[0])[:4] == ["run_id", "rpm", "sample", "motor.resistance"]
    assert list(rows[0])[-3:] == ["warnings", "status", "error"]
    assert rows[0]["rpm"] == "1500.0" and rows[0]["sample"] == "0"
    assert (
        rows[2]["motor.resistance"] == repr(1e-3 + 2) and rows[2]["cycle_end_error_1_deg"] == "1.0"
    )
    assert rows[1]["status"] == "invalid" and rows[1]["error"] == "motor.resistance = -1: bad"
    assert rows[1]["final_error_deg"] == "" and rows[0]["rise_s"] == ""


def test_a_changed_spec_is_refused_unless_fresh(tmp_path):
    SweepStore(tmp_path, load_spec(SPEC))
    other = load_spec({**SPEC, "axes": {"rpm": [1500, 3000]}})
    with pytest.raises(ValueError) as e:
        SweepStore(tmp_path, other)
    msg = str(e.value)
    assert "holds a sweep of another spec" in msg and "[axes]" in msg and "--fresh" in msg
    (tmp_path / "runs.jsonl").write_text('{"run_id": "x"}\n')
    (tmp_path / "mine.txt").write_text("keep")
    SweepStore(tmp_path, other, fresh=True, keep_others=True)
    assert not (tmp_path / "runs.jsonl").exists() and (tmp_path / "mine.txt").exists()
    assert json.loads((tmp_path / "sweep.json").read_text())["fingerprint"] == other.fingerprint()
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "runs.jsonl").write_text("")
    with pytest.raises(ValueError, match="no sweep.json"):
        SweepStore(stray, other)


def test_run_sweep_resumes_without_rerunning(tmp_path):
    calls = []

    class Counting:
        name, workers = "counting", 1

        def describe(self):
            return "counting"

        def map(self, tasks):
            from evvt_mj.sweep.runs import run_one

            for t in tasks:
                calls.append(t["run_id"])
                yield run_one(t)

    seen = []
    res = run_sweep(
        SPEC, tmp_path, executor=Counting(), figures=False, progress=lambda *a: seen.append(a)
    )
    assert res.ran == 3 and res.resumed == 0 and res.status == {"ok": 3} and len(calls) == 3
    assert seen[0] == (0, 3, 0, None) and seen[-1][:3] == (3, 3, 0)
    first = (tmp_path / "results.csv").read_bytes()
    lines = (tmp_path / "runs.jsonl").read_text().splitlines()
    (tmp_path / "runs.jsonl").write_text("\n".join(lines[:2]) + "\n")  # lose the last run
    res = run_sweep(SPEC, tmp_path, executor=Counting(), figures=False)
    assert res.resumed == 2 and res.ran == 1 and len(calls) == 4
    assert (tmp_path / "results.csv").read_bytes() == first
    res = run_sweep(SPEC, tmp_path, executor=Counting(), figures=False)
    assert res.ran == 0 and len(calls) == 4
    assert "3 ok" in (tmp_path / "summary.md").read_text()


# -- --fresh removes exactly a sweep's files ------------------------------------------------


def _a_finished_sweep(out):
    """A sweep's folder as a finished sweep leaves it (figures drawn), with a temporary
    file a kill left behind."""
    res = run_sweep({**SPEC, "axes": {"rpm": [1500, 3000]}}, out)
    assert res.paths["figures"]
    (out / ".summary.md.part.abcd1234.md").write_text("torn")
    (out / "figures" / ".lines_rise_s.png.part.abcd_123.png").write_text("torn")
    return res


@pytest.mark.slow
def test_sweep_files_knows_a_sweeps_files_by_name(tmp_path):
    _a_finished_sweep(tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "figures" / "mine.png").write_text("mine")
    (tmp_path / "figures" / "heatmap_not_a_metric.png").write_text("mine")
    (tmp_path / "results.csv.bak").write_text("mine")
    (tmp_path / "data").mkdir()
    mine, other = sweep_files(tmp_path)
    names = {str(p.relative_to(tmp_path)) for p in mine}
    assert {
        "sweep.json",
        "runs.jsonl",
        "results.csv",
        "summary.md",
        ".summary.md.part.abcd1234.md",
        "figures/.lines_rise_s.png.part.abcd_123.png",
    } <= names
    assert {n for n in names if n.startswith("figures/") and ".part." not in n} == {
        f"figures/{p.name}"
        for p in (tmp_path / "figures").iterdir()
        if p.name not in ("mine.png", "heatmap_not_a_metric.png") and ".part." not in p.name
    }
    assert sorted(str(p.relative_to(tmp_path)) for p in other) == [
        "data",
        "figures/heatmap_not_a_metric.png",
        "figures/mine.png",
        "notes.txt",
        "results.csv.bak",
    ]
    assert ".evvt.lock" not in names  # the lock is never removed


def test_fresh_refuses_a_folder_with_a_users_files_and_names_them(tmp_path):
    """A folder with no sweep, only the user's files (--fresh once removed
    figures/ with the user's mine.png in it)."""
    (tmp_path / "figures").mkdir()
    (tmp_path / "figures" / "mine.png").write_bytes(b"mine")
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ValueError) as e:
        SweepStore(tmp_path, load_spec(SPEC), fresh=True)
    msg = str(e.value)
    assert "figures/mine.png, notes.txt" in msg and "--keep-other-files" in msg
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*")) == [
        "figures",
        "figures/mine.png",
        "notes.txt",
    ]  # nothing written
    SweepStore(tmp_path, load_spec(SPEC), fresh=True, keep_others=True)
    assert (tmp_path / "figures" / "mine.png").read_bytes() == b"mine"
    assert (tmp_path / "notes.txt").read_text() == "mine"


@pytest.mark.slow
def test_fresh_removes_every_file_a_sweep_wrote_and_nothing_else(tmp_path):
    _a_finished_sweep(tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "figures" / "mine.png").write_bytes(b"mine")
    SweepStore(tmp_path, load_spec(SPEC), fresh=True, keep_others=True)
    left = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))
    assert left == [".evvt.lock", "figures", "figures/mine.png", "notes.txt", "sweep.json"]
    assert json.loads((tmp_path / "sweep.json").read_text())["runs"] == 3  # the new spec's


@pytest.mark.slow
def test_fresh_on_a_sweeps_own_folder_leaves_no_empty_figures_folder(tmp_path):
    _a_finished_sweep(tmp_path)
    SweepStore(tmp_path, load_spec(SPEC), fresh=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".evvt.lock", "sweep.json"]


@pytest.mark.parametrize("name", ["results.csv", "summary.md", "figures/lines_rise_s.png"])
def test_a_new_sweep_does_not_overwrite_a_file_of_a_sweeps_name(tmp_path, name):
    """No sweep.json: a results.csv (summary.md, a figure) there is not a sweep's; the
    sweep would overwrite it."""
    (tmp_path / name).parent.mkdir(exist_ok=True)
    (tmp_path / name).write_text("mine")
    with pytest.raises(ValueError, match=f"has {name} but no sweep.json"):
        SweepStore(tmp_path, load_spec(SPEC))
    assert (tmp_path / name).read_text() == "mine" and not (tmp_path / "sweep.json").exists()
