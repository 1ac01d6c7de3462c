"""`evvt animate` (the renderer faked): the options it passes, a saved run replayed, bad
extensions and a missing renderer."""

import sys

import pytest

from evvt_mj.cli import main


def test_animate_simulates_and_renders_with_the_options(
    tmp_path, monkeypatch, capsys, fake_animation
):
    mod = fake_animation()
    out = tmp_path / "a.mp4"
    assert (
        main(
            [
                "animate",
                "--controller",
                "pd",
                "--plant",
                "analytic",
                "--duration",
                "0.1",
                "--out",
                str(out),
                "--width",
                "320",
                "--height",
                "240",
                "--fps",
                "12",
                "--slowmo",
                "4",
                "--frame",
                "world",
                "--no-plot",
            ]
        )
        == 0
    )
    cap = capsys.readouterr()
    assert cap.out.strip().splitlines()[-2:] == [
        f"wrote {out}",
        "4 frames (0.3 s at 12 fps, 4 times slower than the run), 1.5 ms per "
        "frame (render), 0.2 s in total",
    ]
    assert cap.err == ""  # no progress bar off a terminal
    (call,) = mod.calls
    assert (
        call["width"],
        call["height"],
        call["fps"],
        call["slowmo"],
        call["frame"],
        call["plot"],
    ) == (320, 240, 12.0, 4.0, "world", False)
    assert call["params"].sensor.slots == 4 and len(call["trajectory"]) == 21


def test_simulate_npz_then_animate_from(tmp_path, monkeypatch, capsys, fake_animation):
    from evvt_mj.params.groups import EVVTParams
    from evvt_mj.params.presets import bench

    js, npz = tmp_path / "s.json", tmp_path / "s.npz"
    assert (
        main(
            [
                "simulate",
                "--controller",
                "p-bench",
                "--plant",
                "analytic",
                "--duration",
                "0.1",
                "--samples-per-cycle",
                "8",
                "--json",
                str(js),
                "--npz",
                str(npz),
            ]
        )
        == 0
    )
    mod = fake_animation()
    assert main(["animate", "--from", str(npz), "--out", str(tmp_path / "a.gif")]) == 0
    (call,) = mod.calls
    assert call["params"] == bench(sensor__slots=8)
    assert call["trajectory"].meta["controller_name"] == "p-bench"
    assert EVVTParams.from_dict(call["trajectory"].meta["params"]) == call["params"]
    assert (call["width"], call["height"], call["fps"], call["frame"], call["plot"]) == (
        640,
        480,
        30.0,
        "ring",
        True,
    )
    capsys.readouterr()
    # run options do not apply to a saved run; a missing file is a one-line error
    assert main(["animate", "--from", str(npz), "--rpm", "1000", "--out", "a.gif"]) == 2
    assert "--rpm cannot be combined" in capsys.readouterr().err
    assert main(["animate", "--from", str(tmp_path / "no.npz"), "--out", "a.gif"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_animate_bad_extension_exit_2(tmp_path, monkeypatch, capsys, fake_animation):
    fake_animation()
    assert main(["animate", "--out", str(tmp_path / "a.avi")]) == 2
    assert "must end in .mp4 or .gif" in capsys.readouterr().err


@pytest.mark.parametrize("fail", ["runtime", "import"])
def test_animate_without_renderer_exit_1_one_line(
    fail, tmp_path, monkeypatch, capsys, fake_animation
):
    if fail == "runtime":
        fake_animation(fail=RuntimeError("no OpenGL backend (MUJOCO_GL=egl):\ninstall libegl1"))
    else:
        monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", None)
    assert (
        main(
            [
                "animate",
                "--plant",
                "analytic",
                "--duration",
                "0.05",
                "--out",
                str(tmp_path / "a.mp4"),
            ]
        )
        == 1
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("evvt animate: ")
    if fail == "runtime":
        assert err[0] == "evvt animate: no OpenGL backend (MUJOCO_GL=egl): install libegl1"
