"""`evvt sweep`: exit statuses, resuming after a kill, and the two example sweeps on a
reduced size."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

from evvt_mj.cli import main
from evvt_mj.sweep.driver import run_sweep
from evvt_mj.sweep.executors import Serial
from evvt_mj.sweep.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples" / "sweeps"


def write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


QUICK = """[base]
preset = "paper"
[run]
controller = "occ"
duration = 0.05
[axes]
rpm = [1500, 3000]
"""


def test_bad_spec_and_bad_options_exit_2_in_one_line(tmp_path, capsys):
    spec = write(tmp_path, QUICK.replace("rpm = [1500, 3000]", "rmp = [1500]"))
    assert main(["sweep", spec, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "axes.rmp: unknown run option" in err
    with pytest.raises(SystemExit) as e:
        main(["sweep", spec, "--out", "o", "--workers", "2", "--dask-local", "2"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["sweep", spec, "--out", "o", "--workers", "0"])
    assert e.value.code == 2


def test_a_failed_run_is_exit_1_in_one_line_and_recorded(tmp_path, capsys):
    spec = write(tmp_path, QUICK + '"motor.voltage_limit" = [12.0, -1.0]\n')
    out = tmp_path / "o"
    assert main(["sweep", spec, "--out", str(out), "--workers", "1", "--no-figures"]) == 1
    cap = capsys.readouterr()
    assert (
        cap.err.strip().count("\n") == 0 and "2 of 4 runs did not finish ok (2 invalid" in cap.err
    )
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert [r["status"] for r in rows] == ["ok", "invalid", "ok", "invalid"]
    assert "motor.voltage_limit = -1.0: must be a finite number > 0" in rows[1]["error"]
    assert "[4/4]" in cap.out and (out / "summary.md").exists()


def test_a_changed_spec_is_refused_and_fresh_starts_over(tmp_path, capsys):
    out = str(tmp_path / "o")
    assert (
        main(
            [
                "sweep",
                write(tmp_path, QUICK),
                "--out",
                out,
                "--workers",
                "1",
                "--no-figures",
                "--quiet",
            ]
        )
        == 0
    )
    changed = write(tmp_path, QUICK.replace("3000", "4000"), "c.toml")
    assert main(["sweep", changed, "--out", out, "--workers", "1", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "another spec" in err and "--fresh" in err
    assert (
        main(
            ["sweep", changed, "--out", out, "--workers", "1", "--fresh", "--no-figures", "--quiet"]
        )
        == 0
    )
    assert [r["rpm"] for r in csv.DictReader(open(Path(out) / "results.csv"))] == [
        "1500.0",
        "4000.0",
    ]


def test_the_command_line_stays_light():
    code = (
        "import sys, argparse\nfrom evvt_mj.cli import sweep\n"
        "p = argparse.ArgumentParser(); sub = p.add_subparsers()\n"
        "sweep.add_parser(lambda name, help, **kw: sub.add_parser(name, help=help, **kw))\n"
        "print(sorted(m for m in ('numpy', 'matplotlib', 'dask', 'distributed', 'mujoco') "
        "if m in sys.modules))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"


@pytest.mark.slow
def test_kill_mid_sweep_then_resume_gives_every_run_once(tmp_path, capsys):
    spec = write(
        tmp_path,
        """[base]
preset = "bench"
[run]
controller = "occ-bench"
reference = "step"
duration = 0.4
[axes]
rpm = [1500, 2000, 3000, 4000, 5000]
"oil.temperature_c" = [25, 80]
""",
    )
    out = tmp_path / "o"
    log = open(tmp_path / "log.txt", "w")
    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "evvt_mj.cli",
            "sweep",
            spec,
            "--out",
            str(out),
            "--workers",
            "1",
            "--no-figures",
        ],
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    runs = out / "runs.jsonl"
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and p.poll() is None:
            if runs.exists() and runs.read_text().count("\n") >= 3:
                break
            time.sleep(0.02)
        assert p.poll() is None, "the sweep ended before it could be killed"
    finally:
        os.killpg(p.pid, signal.SIGKILL)  # the sweep (its own process group)
        p.wait()
        log.close()
    landed = runs.read_text().count("\n")
    assert 3 <= landed < 10 and not (out / "results.csv").exists()
    with open(runs, "a") as f:  # a line torn by the kill
        f.write('{"run_id": "' + runs.read_text().splitlines()[0][11:20])
    assert main(["sweep", spec, "--out", str(out), "--workers", "1", "--no-figures"]) == 0
    assert f"resumed: {landed} runs were already done, ran {10 - landed}" in capsys.readouterr().out
    ids = [x.run_id for x in load_spec(spec).runs()]
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert [row["run_id"] for row in rows] == ids and all(row["status"] == "ok" for row in rows)
    lines = [json.loads(x) for x in runs.read_text().splitlines()]
    assert sorted(x["run_id"] for x in lines) == sorted(ids)


# -- the two example sweeps, reduced ------------------------------------------------------------


def _example(name):
    return tomllib.loads((EXAMPLES / name).read_text())


@pytest.mark.slow
def test_calibration_map_example_reduced(tmp_path):
    from evvt_mj.studies.benchdata import RISE_TIMES_S

    doc = _example("calibration_map.toml")
    full = load_spec(doc)
    assert len(full) == 9 * 9 * 2 and full.run["controller"] == "occ-bench"
    doc["axes"] = {
        "rpm": [1500, 6000],
        "oil.temperature_c": [25, 110],
        "oil.grade": ["5W-20", "SAE 30"],
    }
    doc["run"]["duration"] = 1.2
    doc["report"]["metrics"] = ["rise_s", "overshoot_pct"]
    res = run_sweep(doc, tmp_path, executor=Serial())
    assert res.status == {"ok": 8}
    rows = {
        (float(r["rpm"]), float(r["oil.temperature_c"]), r["oil.grade"]): r
        for r in csv.DictReader(open(tmp_path / "results.csv"))
    }
    rise = {k: float(v["rise_s"]) for k, v in rows.items()}
    # Sec. 7.4's calibration point: 0.30 s with 5W-20, 0.48 s with SAE 30 (as test_bench)
    assert rise[(1500, 25, "5W-20")] == pytest.approx(RISE_TIMES_S["5W-20"], abs=0.01)
    assert rise[(1500, 25, "SAE 30")] == pytest.approx(RISE_TIMES_S["SAE 30"], abs=0.02)
    assert rise[(6000, 110, "SAE 30")] < rise[(6000, 25, "SAE 30")]  # hot oil is thinner
    summary = (tmp_path / "summary.md").read_text()
    assert "## Where rise_s <= 0.305" in summary and "6 of 8 runs" in summary
    figs = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert "heatmap_rise_s.png" in figs and "lines_rise_s.png" in figs and len(figs) == 4


@pytest.mark.slow
def test_tolerance_monte_carlo_example_reduced(tmp_path):
    from evvt_mj.params.presets import paper

    doc = _example("tolerance_mc.toml")
    full = load_spec(doc)
    assert len(full) == 200 and sorted(full.distributions) == [
        "gears.density",
        "motor.resistance",
        "motor.rotor_inertia",
        "motor.torque_constant",
        "oil.drag_scale",
    ]
    doc["monte_carlo"]["samples"] = 4
    nominal = run_sweep(
        {k: v for k, v in doc.items() if k != "monte_carlo"},
        tmp_path / "nominal",
        executor=Serial(),
        figures=False,
    )
    worst0 = next(iter(nominal.records.values()))["metrics"]["cycle_end_error_worst_deg"]
    res = run_sweep(doc, tmp_path / "mc", executor=Serial())
    assert res.status == {"ok": 4}
    rows = list(csv.DictReader(open(tmp_path / "mc" / "results.csv")))
    p = paper()
    for r in rows:
        for name in full.distributions:
            g, f = name.split(".")
            assert abs(float(r[name]) / getattr(getattr(p, g), f) - 1) <= 0.05 + 1e-12
        worst = float(r["cycle_end_error_worst_deg"])
        assert worst != worst0 and abs(worst - worst0) < 0.1  # +-5 % moves it, a little
    assert len({r["cycle_end_error_worst_deg"] for r in rows}) == 4
    assert sorted(x.name for x in (tmp_path / "mc" / "figures").iterdir())[0].startswith("hist_")
    assert (
        "## Sensitivity to the sampled parameters" in (tmp_path / "mc" / "summary.md").read_text()
    )


# -- misuse: --fresh, two sweeps on one folder, the size guard, a refused scheduler ---------


@pytest.mark.slow
def test_fresh_on_a_folder_of_the_users_files_is_exit_2_naming_them(tmp_path, capsys):
    spec = write(tmp_path, QUICK)
    out = tmp_path / "o"
    (out / "figures").mkdir(parents=True)
    (out / "figures" / "mine.png").write_bytes(b"mine")
    (out / "notes.txt").write_text("mine")
    assert main(["sweep", spec, "--out", str(out), "--workers", "1", "--fresh"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "figures/mine.png, notes.txt" in err[0], err
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*")) == [
        "figures",
        "figures/mine.png",
        "notes.txt",
    ]
    assert (
        main(["sweep", spec, "--out", str(out), "--workers", "1", "--fresh", "--keep-other-files"])
        == 0
    )
    assert (out / "figures" / "mine.png").read_bytes() == b"mine"
    assert (out / "notes.txt").read_text() == "mine" and (out / "results.csv").exists()
    capsys.readouterr()
    assert main(["sweep", spec, "--out", str(out), "--keep-other-files"]) == 2
    assert "--keep-other-files: only with --fresh" in capsys.readouterr().err


@pytest.mark.slow
def test_a_second_sweep_on_the_same_folder_exits_2_at_once(tmp_path):
    """Two real processes: the second is refused while the first holds the folder's lock,
    naming the lock and the first's process id; the first runs every run once."""
    spec = write(
        tmp_path,
        QUICK.replace("duration = 0.05", "duration = 1.0").replace(
            "rpm = [1500, 3000]",
            "rpm = [1500, 1600, 1700, 1800, 1900, 2000, 2100, 2200, 2300, "
            "2400, 2500, 2600, 2700, 2800, 2900, 3000]",
        ),
    )
    out = tmp_path / "o"
    cmd = [
        sys.executable,
        "-m",
        "evvt_mj.cli",
        "sweep",
        spec,
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-figures",
        "--quiet",
    ]
    first = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lock = out / ".evvt.lock"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and first.poll() is None:
            if lock.exists() and lock.read_text().strip() == str(first.pid):
                break
            time.sleep(0.01)
        assert first.poll() is None, first.communicate()
        t0 = time.monotonic()
        second = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        took = time.monotonic() - t0
        still = first.poll() is None
    finally:
        rest = first.communicate(timeout=240)
    assert still, "the first sweep ended before the second was refused: make it longer"
    assert second.returncode == 2, second
    err = second.stderr.strip().splitlines()
    assert len(err) == 1 and str(lock) in err[0] and f"process id {first.pid}" in err[0], err
    assert took < 10  # at once: no run was built
    assert first.returncode == 0, rest
    lines = (out / "runs.jsonl").read_text().splitlines()
    assert len(lines) == 16 and len({json.loads(x)["run_id"] for x in lines}) == 16


def test_a_sweep_too_large_is_refused_at_once_with_its_estimate(tmp_path, capsys):
    axis = ", ".join(str(1000 + k) for k in range(1000))
    spec = write(
        tmp_path,
        QUICK.replace(
            "rpm = [1500, 3000]",
            f'rpm = [{axis}]\n"oil.temperature_c" = [{axis}]\n"sensor.offset_deg" = [{axis}]',
        ),
    )
    out = tmp_path / "o"
    t0 = time.perf_counter()
    assert main(["sweep", spec, "--out", str(out), "--workers", "2"]) == 2
    took = time.perf_counter() - t0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert (
        "1000000000 runs (1000 x 1000 x 1000 grid points) is more than --max-runs 100000" in err[0]
    )
    # 0.05 s simulated = 500 steps of 1e-4 s at 8 us: 4 ms a run, 1e9 runs on 2 workers
    assert "500 physics steps a run" in err[0] and "23.1 days on 2 local worker" in err[0]
    assert "1.2 TB of runs.jsonl" in err[0] and "--max-runs 1000000000" in err[0]
    assert took < 1.0 and not out.exists()


def test_max_runs_allows_a_sweep_and_its_default_is_the_drivers(tmp_path, capsys):
    from evvt_mj.cli import sweep as cli_sweep
    from evvt_mj.sweep import driver

    assert cli_sweep.MAX_RUNS == driver.MAX_RUNS == 100_000
    spec = write(tmp_path, QUICK)
    assert main(["sweep", spec, "--out", str(tmp_path / "o"), "--max-runs", "1"]) == 2
    assert "2 runs (2 grid points) is more than --max-runs 1" in capsys.readouterr().err
    assert (
        main(
            [
                "sweep",
                spec,
                "--out",
                str(tmp_path / "o"),
                "--max-runs",
                "2",
                "--workers",
                "1",
                "--no-figures",
                "--quiet",
            ]
        )
        == 0
    )


@pytest.mark.slow
def test_a_refused_scheduler_writes_nothing(tmp_path):
    """Nothing listens on the address: ValueError, and neither the folder nor a sweep.json
    (it used to be written before the executor connected)."""
    pytest.importorskip("distributed")
    from evvt_mj.sweep.executors import Dask

    out = tmp_path / "new" / "o"
    with pytest.raises(ValueError, match="cannot connect"):
        run_sweep(
            load_spec(tomllib.loads(QUICK)),
            out,
            executor=Dask(address="tcp://127.0.0.1:9", timeout_s=1),
        )
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "kept").mkdir()
    with pytest.raises(ValueError, match="cannot connect"):
        run_sweep(
            load_spec(tomllib.loads(QUICK)),
            tmp_path / "kept",
            executor=Dask(address="tcp://127.0.0.1:9", timeout_s=1),
        )
    assert list((tmp_path / "kept").iterdir()) == []
