"""`evvt reproduce`: its studies listed, its lines off a terminal, and `reproduce all`'s
index (the studies and the animation faked: each is tested on its own)."""

from pathlib import Path

import pytest

from evvt_mj.cli import main


def test_reproduce_bench_is_listed(capsys):
    with pytest.raises(SystemExit) as e:
        main(["reproduce", "bench", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "bench" in out and "sim-study" in out


def test_reproduce_lines_when_not_a_tty(tmp_path, monkeypatch, capsys):
    from evvt_mj.studies import simstudy

    def fake(out, plant="mujoco", log=print):
        log("sim-study: 4 runs")
        log("  [1/4] run: 1.0 s")
        return {"rms_difference_deg": {"table2": 0.5, "table3": 0.7}}

    monkeypatch.setattr(simstudy, "reproduce", fake)
    assert main(["reproduce", "sim-study", "--out", str(tmp_path)]) == 0
    cap = capsys.readouterr()
    assert cap.out.splitlines() == [
        "sim-study: 4 runs",
        "  [1/4] run: 1.0 s",
        "RMS difference to the paper: Table 2 0.50 deg, Table 3 0.70 deg",
    ]
    assert cap.err == ""  # no bar off a terminal
    assert main(["reproduce", "sim-study", "--out", str(tmp_path), "--quiet"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "RMS difference to the paper: Table 2 0.50 deg, Table 3 0.70 deg"
    ]


def test_reproduce_all_cli_writes_index(tmp_path, monkeypatch, capsys, fake_animation):
    from evvt_mj.studies import benchreport, drivetrain, reproduce_all, simstudy

    def study(files, result):
        def run(out, log=print, **kw):
            Path(out).mkdir(parents=True)
            for f in files:
                (Path(out) / f).write_text("x")
            log("  [1/1] run: 1.0 s")
            return result

        return run

    monkeypatch.setattr(
        simstudy,
        "reproduce",
        study(
            ("report.md", "results.json", "fig6.png", "fig7.png"),
            {"rms_difference_deg": {"table2": 0.123, "table3": 0.456}},
        ),
    )
    monkeypatch.setattr(
        benchreport,
        "reproduce",
        study(
            ("report.md", "results.json", "table6.png"),
            {"summary": {"rise_ratio": 1.6}, "figures": {"table6": "table6.png"}},
        ),
    )
    quick_study = study(("report.md", "results.json"), {"quick": True})

    def drive(out, log=print, quick=False):  # its quick form, run for real in
        assert quick  # tests/test_drivetrain_study.py
        return quick_study(out, log)

    monkeypatch.setattr(drivetrain, "reproduce", drive)
    monkeypatch.setattr(reproduce_all, "showcase_run", lambda: ("trajectory", "params"))
    fake_animation()
    assert main(["reproduce", "all", "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    from evvt_mj.studies.benchsummary import summary_label

    assert "Table 2 0.12 deg, Table 3 0.46 deg" in out
    assert f"{summary_label('rise_ratio')}: 1.6" in out and "rise_ratio" not in out
    assert f"wrote {tmp_path / 'index.md'}" in out
    # with its progress lines (not a terminal) the index is still said once
    assert main(["reproduce", "all", "--out", str(tmp_path / "new")]) == 0
    out = capsys.readouterr().out
    assert out.count("index.md") == 1 and f"wrote {tmp_path / 'new' / 'index.md'}" in out
    assert out.splitlines()[0] == f"created folder {tmp_path / 'new'}"
    text = (tmp_path / "index.md").read_text()
    for link in (
        "(sim-study/report.md)",
        "(bench/report.md)",
        "(sim-study/fig6.png)",
        "(bench/table6.png)",
        "(animation.mp4)",
        "(drivetrain/report.md)",
    ):
        assert link in text, link


def test_reproduce_all_rejects_plant(tmp_path, capsys):
    assert main(["reproduce", "all", "--plant", "analytic", "--out", str(tmp_path / "x")]) == 2
    assert "--plant analytic: only for sim-study" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
