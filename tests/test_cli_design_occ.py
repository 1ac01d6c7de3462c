"""`evvt design-occ`: (42) and (59) re-derived, an infeasible bound, a plant it cannot
design for, and --params only with the identified plant."""

import json

import pytest

from evvt_mj.cli import main


@pytest.mark.slow
def test_design_occ_paper_reproduces_42(tmp_path, capsys):
    js, pn = tmp_path / "occ.json", tmp_path / "occ.png"
    assert main(["design-occ", "--json", str(js), "--plot", str(pn)]) == 0
    doc = json.loads(js.read_text())
    assert doc["status"] == "converged" and doc["converged"] and doc["plant"] == "paper"
    assert doc["weights"] == {"Wp": 2.0, "V": 0.01, "R": 1.0}  # eq. (41)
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
    cap = capsys.readouterr()
    assert "status: infeasible" not in cap.out  # said once, on stderr, with what to try
    err = cap.err.strip().splitlines()
    assert len(err) == 1 and err[0].count("infeasible:") == 2 and "try a larger --ybar" in err[0]


def test_design_occ_without_json_prints_the_design(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["design-occ", "--plant", "bench", "--ybar", "306"]) == 0
    out = capsys.readouterr().out
    assert "status: converged" in out and "largest difference to" in out and "wrote" not in out
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_design_occ_on_a_plant_it_cannot_design_for_is_exit_1(tmp_path, capsys):
    """The short PRBS's identified plant has an uncontrollable unstable mode: the run
    failed (exit 1, what to try), not a bad argument (exit 2); nothing written."""
    js = tmp_path / "occ.json"
    assert (
        main(
            [
                "design-occ",
                "--plant",
                "identified",
                "--prbs-order",
                "9",
                "--quiet",
                "--json",
                str(js),
            ]
        )
        == 1
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not stabilisable" in err[0] and "try" in err[0], err
    assert not js.exists()


def test_design_occ_bench_explicit_weights(tmp_path):
    js = tmp_path / "occ.json"
    assert (
        main(
            [
                "design-occ",
                "--plant",
                "bench",
                "--ybar",
                "306",
                "--wp",
                "1",
                "--v",
                "0.01",
                "--r",
                "1",
                "--json",
                str(js),
            ]
        )
        == 0
    )
    doc = json.loads(js.read_text())
    assert doc["target"] == "(59)" and doc["max_mag_db"] < 0.5 and doc["ybar"] == 306.0


def test_design_occ_params_only_with_identified(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["design-occ", "--params", "p.toml", "--json", "x.json"]) == 2
    assert "--params p.toml: only with --plant identified" in capsys.readouterr().err
