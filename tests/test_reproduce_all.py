"""evvt_mj.studies.reproduce_all: both studies, the animation (or a note) and index.md, with the
studies and the renderer replaced by fakes (the real ones take minutes / need OpenGL)."""

import re
import sys
import types
from pathlib import Path

import pytest

from evvt_mj.studies import benchreport, drivetrain, reproduce_all, simstudy


def fake_studies(monkeypatch):
    def sim(out, plant="mujoco", log=print, **kw):
        out = Path(out)
        out.mkdir(parents=True)
        for f in ("report.md", "results.json", "fig6.png", "fig7.png"):
            (out / f).write_text("x")
        log("sim-study: 2 runs")
        return {
            "rms_difference_deg": {"table2": 0.123, "table3": 0.456, "all": 0.3},
            "figures": ["fig6.png", "fig7.png"],
            "plant": plant,
        }

    def bench(out, log=print, **kw):
        out = Path(out)
        out.mkdir(parents=True)
        for f in ("report.md", "results.json", "table6.png", "oil.png"):
            (out / f).write_text("x")
        log("bench: 2 runs")
        log("  [1/2] step grade=5W-20: 1.0 s")
        log("  [2/2] step grade=SAE 30: 1.0 s")
        return {
            "summary": {"rise_ratio": 1.6, "occ59_max_db": 0.29, "rise_s_SAE 30": 0.48},
            "figures": {"table6": "table6.png", "oil": "oil.png"},
        }

    def drive(out, log=print, quick=False, **kw):
        out = Path(out)
        out.mkdir(parents=True)
        for f in ("report.md", "results.json"):
            (out / f).write_text("x")
        assert quick
        return {
            "quick": True,
            "table6": [
                {
                    "rpm": 1000,
                    "freq_hz": 1.0,
                    "stiffness": 1000.0,
                    "controller": "OCC",
                    "mag": 0.91,
                    "paper_mag": 1.35,
                },
                {
                    "rpm": 1000,
                    "freq_hz": 1.0,
                    "stiffness": None,
                    "controller": "OCC",
                    "mag": 0.99,
                    "paper_mag": 1.35,
                },
            ],
            "tables23_meshes": [
                {
                    "variant": "rigid, no play",
                    "overrides": {},
                    "rms_pd_deg": 2.44,
                    "pd_cycle4_max_deg": 0.21,
                },
                {
                    "variant": "play 0.3 mm",
                    "overrides": {"gears__backlash": 3e-4},
                    "rms_pd_deg": 1.78,
                    "pd_cycle4_max_deg": 1.7,
                },
            ],
        }

    monkeypatch.setattr(simstudy, "reproduce", sim)
    monkeypatch.setattr(benchreport, "reproduce", bench)
    monkeypatch.setattr(drivetrain, "reproduce", drive)
    monkeypatch.setattr(reproduce_all, "showcase_run", lambda: ("trajectory", "params"))


def fake_animation(monkeypatch, fail=None):
    mod = types.ModuleType("evvt_mj.render.animation")

    def animate(trajectory, out, params=None, progress=None, **kw):
        if fail:
            raise fail
        for k in range(3):
            if progress:
                progress(k + 1, 3)
        Path(out).write_bytes(b"video")
        return types.SimpleNamespace(path=Path(out), frames=3, render_ms_per_frame=2.5, total_s=0.2)

    mod.animate = animate
    monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", mod)
    return mod


def _links(text):
    return re.findall(r"\]\(([^)]+)\)", text)


def test_reproduce_all_writes_index_with_relative_links(tmp_path, monkeypatch):
    fake_studies(monkeypatch)
    fake_animation(monkeypatch)
    lines = []
    res = reproduce_all.reproduce_all(tmp_path / "out", log=lines.append)
    index = tmp_path / "out" / "index.md"
    text = index.read_text()
    assert res["index"] == str(index) and res["animation"]["frames"] == 3
    links = _links(text)
    for link in (
        "sim-study/report.md",
        "sim-study/results.json",
        "sim-study/fig6.png",
        "sim-study/fig7.png",
        "bench/report.md",
        "bench/results.json",
        "bench/table6.png",
        "bench/oil.png",
        "animation.mp4",
        "drivetrain/report.md",
        "drivetrain/results.json",
    ):
        assert link in links, link
    for link in links:  # relative, and every target exists
        assert not link.startswith("/") and (index.parent / link).exists(), link
    assert "0.123" in text and "0.456" in text  # Tables 2 and 3
    assert "| Sec. 7.4: rise-time ratio SAE 30 / 5W-20 at 25 °C [-] (paper 1.60) | 1.6 |" in text
    assert (
        "| Sec. 7.4 (Fig. 15): 10-90 % rise time of the 20 deg step, SAE 30 at 25 °C [s] "
        "(paper 0.48) | 0.48 |" in text
    )
    for raw in ("rise_ratio", "rise_s_", "occ59_max_db", "`"):  # no raw keys
        assert raw not in text.split("## Bench study")[1].split("\n## ")[0], raw
    assert "[Fig. 15 (Sec. 7.4)](bench/oil.png)" in text and "Tables 5-6" in text
    assert any("animation: wrote" in line for line in lines)
    assert (
        "| Table 6 at 1000 rpm, 1 Hz: largest magnitude behind a belt [-] (paper 1.35) | "
        "0.91 (OCC, 1000 N m/rad) |"
    ) in text  # the rigid row left out
    assert "(play 0.3 mm; worst cycle-4 error then, crank deg) | 1.78 (1.7) |" in text


def test_reproduce_all_notes_a_missing_renderer_and_goes_on(tmp_path, monkeypatch):
    fake_studies(monkeypatch)
    fake_animation(monkeypatch, fail=RuntimeError("no OpenGL backend:\ninstall libegl1"))
    lines = []
    res = reproduce_all.reproduce_all(tmp_path, log=lines.append)
    assert res["animation"]["path"] is None
    note = [line for line in lines if line.startswith("animation: skipped")]
    assert note == ["animation: skipped (no OpenGL backend: install libegl1)"]
    text = (tmp_path / "index.md").read_text()
    assert "Skipped: no OpenGL backend: install libegl1." in text
    assert "animation.mp4" not in _links(text)


def test_reproduce_all_without_the_animation_module(tmp_path, monkeypatch):
    fake_studies(monkeypatch)
    monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", None)  # import fails
    res = reproduce_all.reproduce_all(tmp_path, log=lambda m: None)
    assert "ModuleNotFoundError" in res["animation"]["skipped"]
    assert (tmp_path / "index.md").exists()


def test_index_markdown_defaults(tmp_path):
    text = reproduce_all.index_markdown(
        tmp_path,
        {"rms_difference_deg": {"table2": 1.0, "table3": 2.0}},
        {"summary": {}},
        {"path": None, "skipped": "x"},
    )
    assert "sim-study/fig6.png" in _links(text) and "sim-study/fig7.png" in _links(text)


@pytest.mark.parametrize("name", ["report.md", "fig 6.png"])
def test_links_are_url_quoted(tmp_path, name):
    link = reproduce_all._link(tmp_path, tmp_path / "sim-study" / name)
    assert link.endswith(f"(sim-study/{name.replace(' ', '%20')})")
