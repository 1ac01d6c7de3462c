"""`evvt view`: headless, and with a (faked) display."""

from evvt_mj.cli import main


def test_view_headless_exit_1(monkeypatch, capsys):
    from evvt_mj.render.viewer import NO_DISPLAY

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "--controller", "pd", "--rpm", "2000"]) == 1
    cap = capsys.readouterr()
    assert cap.err == NO_DISPLAY + "\n" and cap.out == ""
    assert NO_DISPLAY.startswith("evvt view: no display (DISPLAY/WAYLAND_DISPLAY unset)")


def test_view_with_a_display_steps_the_loop(monkeypatch, capsys, tmp_path):
    import contextlib
    import types

    import mujoco.viewer

    v = types.SimpleNamespace(syncs=0, lock=contextlib.nullcontext)
    v.is_running = lambda: v.syncs < 3
    v.sync = lambda: setattr(v, "syncs", v.syncs + 1)
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(
        mujoco.viewer, "launch_passive", lambda m, d, **kw: contextlib.nullcontext(v)
    )
    f = tmp_path / "p.toml"
    f.write_text('preset = "bench"\n')
    assert main(["view", "--controller", "occ-bench", "--params", str(f), "--slowmo", "0.01"]) == 0
    assert v.syncs == 3 and "bench preset" in capsys.readouterr().out
