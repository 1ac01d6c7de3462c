"""`evvt simulate`: its outputs, presets and their warnings, parameter files, bad
arguments and a run that fails."""

import json

import pytest

from evvt_mj.cli import main


def test_simulate_writes_json_csv_plot(tmp_path):
    import json

    from evvt_mj.cli import main

    js, cs, pn = tmp_path / "r.json", tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(
        [
            "simulate",
            "--controller",
            "pdff",
            "--plant",
            "analytic",
            "--rpm",
            "2000",
            "--samples-per-cycle",
            "8",
            "--json",
            str(js),
            "--csv",
            str(cs),
            "--plot",
            str(pn),
        ]
    )
    assert rc == 0
    doc = json.loads(js.read_text())
    for k in (
        "t_s",
        "reference_deg",
        "phase_deg",
        "measured_deg",
        "command_deg_s",
        "cycle_end_error_deg",
        "params",
    ):
        assert k in doc
    assert len(doc["cycle_end_error_deg"]) == 4
    assert doc["params"]["sensor"]["slots"] == 8 and doc["rpm"] == 2000.0
    assert cs.stat().st_size > 0 and pn.stat().st_size > 1000
    # one name per quantity: every trajectory column of the JSON is the CSV's column of
    # the same name, value for value, and every key has its unit
    import csv

    with open(cs, newline="") as f:
        rows = list(csv.DictReader(f))
    for k in ("t_s", "reference_deg", "phase_deg", "measured_deg", "command_deg_s", "crank_deg"):
        assert [float(r[k]) for r in rows] == pytest.approx(doc[k], nan_ok=True), k
    assert set(doc["events"]) == {"t_s", "phase_deg", "measured_deg"}
    assert "t" not in doc and "command" not in doc and "command_unit" not in doc
    assert {"t_s", "command_deg_s", "cycle_end_t_s"} <= set(doc["units"])


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "--controller", "lqr", "--json", "x.json"],
        ["simulate", "--rpm", "0", "--json", "x.json"],
        ["simulate", "--samples-per-cycle", "65", "--json", "x.json"],
        ["simulate", "--reference", "sine", "--frequency", "-1", "--json", "x.json"],
        ["reproduce", "table9", "--out", "x"],
    ],
)
def test_simulate_bad_arguments_exit_2(args, tmp_path, monkeypatch, capsys):
    from evvt_mj.cli import main

    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        rc = main(args)
        raise SystemExit(rc)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "error" in err[0]
    assert not (tmp_path / "x.json").exists()


def test_simulate_bench_preset_occ_bench(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert (
        main(
            [
                "simulate",
                "--preset",
                "bench",
                "--controller",
                "occ-bench",
                "--duration",
                "0.3",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    doc = json.loads(js.read_text())
    assert doc["preset"] == "bench" and doc["controller_name"] == "occ-bench"
    assert "warning" not in capsys.readouterr().err


@pytest.mark.parametrize("preset, warned", [(None, False), ("paper", True), ("bench", False)])
def test_simulate_p_bench_preset_and_warning(preset, warned, tmp_path, capsys):
    js = tmp_path / "s.json"
    extra = [] if preset is None else ["--preset", preset]
    assert (
        main(
            [
                "simulate",
                "--controller",
                "p-bench",
                "--plant",
                "analytic",
                "--duration",
                "0.3",
                "--json",
                str(js),
                *extra,
            ]
        )
        == 0
    )
    assert json.loads(js.read_text())["preset"] == (preset or "bench")
    assert ("warning" in capsys.readouterr().err) == warned


def test_simulate_paper_law_defaults_to_paper_preset(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert (
        main(
            [
                "simulate",
                "--controller",
                "pd",
                "--plant",
                "analytic",
                "--duration",
                "0.3",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    assert json.loads(js.read_text())["preset"] == "paper"
    assert "warning" not in capsys.readouterr().err


def test_simulate_help_names_the_bench_unit(capsys):
    from controllers.units import DEG_S_PER_BENCH_UNIT

    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert f"{DEG_S_PER_BENCH_UNIT:g} deg/s" in out and "--preset" in out


def test_simulate_params_file_applied_and_options_override(tmp_path):
    part = tmp_path / "part.toml"
    part.write_text(
        'preset = "bench"\n[engine]\nrpm = 2000\n[sensor]\nslots = 8\n'
        "[cam]\nfriction_torque = 1.5\n"
    )
    js = tmp_path / "s.json"
    assert (
        main(
            [
                "simulate",
                "--params",
                str(part),
                "--controller",
                "p-bench",
                "--plant",
                "analytic",
                "--duration",
                "0.2",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    doc = json.loads(js.read_text())
    assert doc["preset"] == "bench" and doc["params_file"] == str(part)
    assert doc["params"]["cam"]["friction_torque"] == 1.5
    assert doc["params"]["engine"]["rpm"] == 2000.0 and doc["rpm"] == 2000.0  # file's rpm runs
    assert doc["params"]["sensor"]["slots"] == 8 and doc["samples_per_cycle"] == 8
    # explicit options override the file, the rest of the file stays
    assert (
        main(
            [
                "simulate",
                "--params",
                str(part),
                "--controller",
                "p-bench",
                "--plant",
                "analytic",
                "--duration",
                "0.2",
                "--rpm",
                "1000",
                "--samples-per-cycle",
                "16",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    doc = json.loads(js.read_text())
    assert doc["rpm"] == 1000.0 and doc["params"]["engine"]["rpm"] == 1000.0
    assert doc["params"]["sensor"]["slots"] == 16 and doc["params"]["cam"]["friction_torque"] == 1.5


def test_paper_law_on_the_bench_preset_warns(tmp_path, capsys):
    from evvt_mj.cli import main

    rc = main(
        [
            "simulate",
            "--controller",
            "occ",
            "--preset",
            "bench",
            "--duration",
            "0.1",
            "--json",
            str(tmp_path / "r.json"),
        ]
    )
    assert rc == 0
    assert "designed for the simulation plant (40)" in capsys.readouterr().err


def test_simulate_warns_on_stderr_when_the_run_sits_on_a_stop(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert (
        main(
            [
                "simulate",
                "--reference",
                "step",
                "--centre",
                "30",
                "--amplitude",
                "30",
                "--duration",
                "1",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    captured = capsys.readouterr()
    warn = [x for x in captured.err.splitlines() if "warning" in x]
    assert any("advance end stop" in x for x in warn) and any("phasing range" in x for x in warn)
    assert "health: at the retard stop" in captured.out
    assert json.loads(js.read_text())["health"]["at_advance_stop_share"] > 0.5


def test_simulate_run_that_fails_is_exit_1_one_line_and_writes_nothing(tmp_path, capsys):
    pf = tmp_path / "p.toml"
    pf.write_text('preset = "paper"\n[governor]\nki = 1e9\n[motor]\nvoltage_limit = 1e9\n')
    js = tmp_path / "s.json"
    assert main(["simulate", "--params", str(pf), "--json", str(js)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("evvt simulate: the run failed: MuJoCo warning")
    assert "mjWARN_BADQACC" in err[0] and not js.exists()


def test_paper_preset_cold_oil_same_from_options_and_from_a_file(tmp_path):
    """--oil-temp on the paper preset acts as the same value in a --params file does."""
    pf = tmp_path / "cold.toml"
    pf.write_text('preset = "paper"\n[oil]\ntemperature_c = -20.0\n')
    docs = []
    for extra in (["--oil-temp", "-20"], ["--params", str(pf)]):
        js = tmp_path / f"{len(docs)}.json"
        assert main(["simulate", "--duration", "0.1", "--json", str(js)] + extra) == 0
        docs.append(json.loads(js.read_text()))
    assert docs[0]["params"] == docs[1]["params"]
    assert docs[0]["phase_deg"] == docs[1]["phase_deg"]
    assert docs[0]["params"]["oil"]["temperature_c"] == -20.0
