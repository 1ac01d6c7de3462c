"""`evvt params`: a preset or a partial file dumped as TOML."""

from evvt_mj.cli import main


def test_params_dump_stdout_and_file(tmp_path, capsys):
    from evvt_mj.params.paramfile import load_toml
    from evvt_mj.params.presets import bench

    assert main(["params", "--dump"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# EVVT model parameters: the paper preset") and "[motor]" in out
    f = tmp_path / "b.toml"
    assert main(["params", "--dump", str(f), "--preset", "bench"]) == 0
    assert f"wrote {f}" in capsys.readouterr().out
    assert load_toml(f) == bench()
    # a partial file, resolved into the full set it gives
    part, full = tmp_path / "part.toml", tmp_path / "full.toml"
    part.write_text('preset = "bench"\n[oil]\ntemperature_c = 90\n')
    assert main(["params", "--params", str(part), "--dump", str(full)]) == 0
    assert load_toml(full) == bench(oil__temperature_c=90.0)
