"""CLI: model export, validate rows/JSON, simulate presets, identify, design-occ, error paths."""
import json
import subprocess
import sys

import mujoco
import pytest

from evvt_mj.cli import main


def test_model_export(tmp_path, capsys):
    out = tmp_path / "m.xml"
    assert main(["model", "--sun-teeth", "24", "--ring-teeth", "72", "--planet-teeth", "24",
                 "--planets", "3", "--export", str(out)]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.neq == 6


def test_model_bad_value_is_one_line(tmp_path, capsys):
    assert main(["model", "--ring-teeth", "61", "--export", str(tmp_path / "x.xml")]) == 2
    err = capsys.readouterr().err
    assert "gears.ring_teeth = 61" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.xml").exists()


def test_bad_argument_exit_2():
    r = subprocess.run([sys.executable, "-m", "evvt_mj.cli", "model", "--planets", "x",
                        "--export", "y"], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_validate_json(tmp_path, monkeypatch):
    from evvt_mj import validate
    monkeypatch.setattr(validate, "ALL_CHECKS", (validate.check_paper_transfer_functions,
                                                 validate.check_reflected_inertia))
    out = tmp_path / "v.json"
    assert main(["validate", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["passed"] and {"check", "quantity", "analytic", "mujoco", "error", "tolerance",
                              "verdict"} <= set(doc["rows"][0])


def test_validate_fails_with_status_1(monkeypatch):
    from evvt_mj import validate
    monkeypatch.setattr(validate, "ALL_CHECKS",
                        (lambda: [validate.Row("x", "y", 1.0, 2.0, 1.0, 0.1)],))
    assert main(["validate"]) == 1


def test_simulate_writes_json_csv_plot(tmp_path):
    import json
    from evvt_mj.cli import main
    js, cs, pn = tmp_path / "r.json", tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(["simulate", "--controller", "pdff", "--plant", "analytic", "--rpm", "2000",
               "--samples-per-cycle", "8", "--json", str(js), "--csv", str(cs), "--plot", str(pn)])
    assert rc == 0
    doc = json.loads(js.read_text())
    for k in ("t", "reference_deg", "phase_deg", "measured_deg", "command",
              "cycle_end_error_deg", "params"):
        assert k in doc
    assert len(doc["cycle_end_error_deg"]) == 4
    assert doc["params"]["sensor"]["slots"] == 8 and doc["rpm"] == 2000.0
    assert cs.stat().st_size > 0 and pn.stat().st_size > 1000


@pytest.mark.parametrize("args", [
    ["simulate", "--controller", "lqr", "--json", "x.json"],
    ["simulate", "--rpm", "0", "--json", "x.json"],
    ["simulate", "--samples-per-cycle", "65", "--json", "x.json"],
    ["simulate", "--reference", "sine", "--frequency", "-1", "--json", "x.json"],
    ["reproduce", "table9", "--out", "x"],
])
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


# --- design-occ, identify, simulate --preset, reproduce bench ----------------------------

def test_design_occ_paper_reproduces_42(tmp_path, capsys):
    js, pn = tmp_path / "occ.json", tmp_path / "occ.png"
    assert main(["design-occ", "--json", str(js), "--plot", str(pn)]) == 0
    doc = json.loads(js.read_text())
    assert doc["status"] == "converged" and doc["converged"] and doc["plant"] == "paper"
    assert doc["weights"] == {"Wp": 2.0, "V": 0.01, "R": 1.0}            # eq. (41)
    assert doc["target"] == "(42)" and doc["max_mag_db"] < 0.2
    assert abs(doc["Y"][0] / doc["ybar"] - 1) < 1e-4 and 4.5 < doc["ybar"] < 5.5
    assert len(doc["controller"]["den"]) == 5 and len(doc["controller_ss"]["A"]) == 4
    assert pn.stat().st_size > 1000
    assert "(42)" in capsys.readouterr().out


def test_design_occ_infeasible_exits_1_and_writes_json(tmp_path, capsys):
    js = tmp_path / "occ.json"
    assert main(["design-occ", "--plant", "paper", "--ybar", "0.1", "--json", str(js)]) == 1
    doc = json.loads(js.read_text())
    assert doc["status"] == "infeasible" and not doc["converged"] and "infeasible" in doc["message"]
    assert doc["max_mag_db"] is None
    assert "infeasible" in capsys.readouterr().out


def test_design_occ_bench_explicit_weights(tmp_path):
    js = tmp_path / "occ.json"
    assert main(["design-occ", "--plant", "bench", "--ybar", "306", "--wp", "1", "--v", "0.01",
                 "--r", "1", "--json", str(js)]) == 0
    doc = json.loads(js.read_text())
    assert doc["target"] == "(59)" and doc["max_mag_db"] < 0.5 and doc["ybar"] == 306.0


@pytest.mark.parametrize("args, option", [
    (["design-occ", "--ybar", "-1", "--json", "x.json"], "--ybar"),
    (["design-occ", "--wp", "0", "--json", "x.json"], "--wp"),
    (["design-occ", "--plant", "identified", "--rpm", "0", "--json", "x.json"], "--rpm"),
    (["design-occ", "--plant", "paper", "--rpm", "1500", "--json", "x.json"], "--rpm"),
    (["identify", "--rpm", "0", "--json", "x.json"], "--rpm"),
    (["identify", "--rpm", "1234", "--prbs-order", "9", "--json", "x.json"], "--rpm"),
    (["identify", "--rpm", "1500", "--prbs-order", "20", "--json", "x.json"], "--prbs-order"),
    (["identify", "--rpm", "1500", "--prbs-order", "5", "--json", "x.json"], "--prbs-order"),
    (["identify", "--rpm", "1500", "--prbs-order", "9", "--markov", "100", "--json", "x.json"],
     "--markov"),
    (["reproduce", "bench", "--plant", "analytic", "--out", "x"], "--plant"),
])
def test_new_commands_bad_values_exit_2(args, option, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        raise SystemExit(main(args))
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "error" in err[0] and option in err[0], err
    assert not (tmp_path / "x.json").exists() and not (tmp_path / "x").exists()


def test_identify_short_prbs_on_mujoco(tmp_path, capsys):
    js = tmp_path / "id.json"
    assert main(["identify", "--rpm", "1500", "--prbs-order", "9", "--json", str(js),
                 "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "running" not in out and "poles" in out and "residual ratio" in out
    doc = json.loads(js.read_text())
    assert len(doc["identified"]["poles"]) == 4 and len(doc["eq56"]["poles"]) == 4
    s = doc["settings"]
    assert s["preset"] == "bench" and s["plant"] == "mujoco" and s["prbs_order"] == 9
    assert s["markov_default_lowered"] and s["n_markov_fast"] == 4 * s["markov_output"]
    assert doc["eq56"]["den"] == [1.0, 12.2, 159.0, -62.0, 11.0]
    assert doc["preset_plant"]["dc_gain"] is None               # integrator -> JSON null
    assert 0 < doc["residual_ratio"] < 0.5 and isinstance(doc["auto_order"], int)


def test_markov_default_is_table5_at_order_13():
    from evvt_mj.cli import _markov_output
    assert _markov_output(None, 13, 1500.0, 4) == (100, False)
    assert _markov_output(None, 13, 1000.0, 4) == (100, False)
    n, lowered = _markov_output(None, 9, 1500.0, 4)
    assert lowered and 2 <= n < 100
    assert _markov_output(25, 9, 1500.0, 4) == (25, False)


def test_simulate_bench_preset_occ_bench(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert main(["simulate", "--preset", "bench", "--controller", "occ-bench", "--duration", "0.3",
                 "--json", str(js)]) == 0
    doc = json.loads(js.read_text())
    assert doc["preset"] == "bench" and doc["controller_name"] == "occ-bench"
    assert "warning" not in capsys.readouterr().err


@pytest.mark.parametrize("preset, warned", [(None, False), ("paper", True), ("bench", False)])
def test_simulate_p_bench_preset_and_warning(preset, warned, tmp_path, capsys):
    js = tmp_path / "s.json"
    extra = [] if preset is None else ["--preset", preset]
    assert main(["simulate", "--controller", "p-bench", "--plant", "analytic", "--duration", "0.3",
                 "--json", str(js), *extra]) == 0
    assert json.loads(js.read_text())["preset"] == (preset or "bench")
    assert ("warning" in capsys.readouterr().err) == warned


def test_simulate_paper_law_defaults_to_paper_preset(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert main(["simulate", "--controller", "pd", "--plant", "analytic", "--duration", "0.3",
                 "--json", str(js)]) == 0
    assert json.loads(js.read_text())["preset"] == "paper"
    assert "warning" not in capsys.readouterr().err


def test_model_bench_preset(tmp_path):
    b, p = tmp_path / "b.xml", tmp_path / "p.xml"
    assert main(["model", "--preset", "bench", "--export", str(b)]) == 0
    assert main(["model", "--export", str(p)]) == 0
    assert mujoco.MjModel.from_xml_path(str(b)).neq == 6
    assert b.read_text() != p.read_text()        # bench rotor inertia, drag, voltage limit


def test_reproduce_bench_is_listed(capsys):
    with pytest.raises(SystemExit) as e:
        main(["reproduce", "bench", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "bench" in out and "sim-study" in out


def test_simulate_help_names_the_bench_unit(capsys):
    from controllers.units import DEG_S_PER_BENCH_UNIT
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert f"{DEG_S_PER_BENCH_UNIT:g} deg/s" in out and "--preset" in out
