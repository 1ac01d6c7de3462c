"""The example scripts run (so they cannot rot)."""
import runpy
import sys
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


def test_hold_and_phase(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["hold_and_phase.py", str(tmp_path / "x.csv")])
    runpy.run_path(str(SCRIPTS / "hold_and_phase.py"), run_name="__main__")
    assert (tmp_path / "x.csv").exists()
    assert "crank deg" in capsys.readouterr().out


def test_benchmark_runs(monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["benchmark_step.py", "0.02"])
    runpy.run_path(str(SCRIPTS / "benchmark_step.py"), run_name="__main__")
    assert "ratio" in capsys.readouterr().out
