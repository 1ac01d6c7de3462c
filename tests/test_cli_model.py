"""`evvt model`: the MJCF export, its gears, presets and parameter files."""

import mujoco

from evvt_mj.cli import main


def test_model_export(tmp_path, capsys):
    out = tmp_path / "m.xml"
    assert (
        main(
            [
                "model",
                "--sun-teeth",
                "24",
                "--ring-teeth",
                "72",
                "--planet-teeth",
                "24",
                "--planets",
                "3",
                "--export",
                str(out),
            ]
        )
        == 0
    )
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.neq == 6


def test_model_bad_value_is_one_line(tmp_path, capsys):
    assert main(["model", "--ring-teeth", "61", "--export", str(tmp_path / "x.xml")]) == 2
    err = capsys.readouterr().err
    assert "gears.ring_teeth = 61" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.xml").exists()


def test_model_bench_preset(tmp_path):
    b, p = tmp_path / "b.xml", tmp_path / "p.xml"
    assert main(["model", "--preset", "bench", "--export", str(b)]) == 0
    assert main(["model", "--export", str(p)]) == 0
    assert mujoco.MjModel.from_xml_path(str(b)).neq == 6
    assert b.read_text() != p.read_text()  # bench rotor inertia, drag, voltage limit


def test_model_params_file_and_preset_base(tmp_path):
    f = tmp_path / "g.toml"
    f.write_text("[gears]\nsun_teeth = 24\nring_teeth = 72\nplanet_teeth = 24\n")
    out = tmp_path / "m.xml"
    assert main(["model", "--params", str(f), "--planets", "1", "--export", str(out)]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).neq == 2  # 1 planet x 2 meshes
