"""CLI: model export, validate rows/JSON, error paths."""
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
