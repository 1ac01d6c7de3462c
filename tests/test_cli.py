"""CLI: model export, validate rows/JSON, simulate presets, identify, design-occ, error paths."""
import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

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


#: Heavy packages the command line must not load before a command needs them.
HEAVY = ("control", "matplotlib", "scipy", "mujoco", "PIL", "imageio")


def _imported_after(code: str) -> list[str]:
    """The HEAVY packages a fresh interpreter has imported after ``code``."""
    probe = (f"import sys\n{code}\n"
             f"print(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r})))")
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1].replace("'", '"'))


def test_parser_and_help_import_no_heavy_package():
    """`evvt --help` (and every command's parser) loads neither python-control, SciPy,
    matplotlib nor MuJoCo: they are imported where a command uses them."""
    assert _imported_after("import evvt_mj.cli\nevvt_mj.cli.build_parser()") == []
    assert _imported_after("import evvt_mj.cli\ntry:\n    evvt_mj.cli.main(['--help'])\n"
                           "except SystemExit:\n    pass") == []


def test_default_simulate_run_loads_no_opengl(tmp_path):
    """The default `evvt simulate` (OCC (42) + ff on the Sec. 4 transition) renders
    nothing, so it loads no OpenGL backend; its controller's laws are the table of the
    presets' sampled laws (controllers._sampled), so it loads neither python-control nor
    the SciPy and matplotlib modules that python-control brings."""
    out = tmp_path / "run.json"
    code = ("import sys\nimport evvt_mj.cli\n"
            f"sys.argv = ['evvt', 'simulate', '--json', {str(out)!r}]\n"
            "assert evvt_mj.cli.main() == 0\n"
            "bad = [m for m in ('mujoco.egl', 'mujoco.osmesa', 'mujoco.glfw', 'OpenGL', "
            "'control', 'scipy.signal', 'scipy.stats', 'scipy.optimize', 'matplotlib', "
            "'controllers.occ') if m in sys.modules]\n"
            "assert not bad, bad\n")
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                       env=env)
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["cycle_end_error_deg"]


def test_main_called_from_a_program_leaves_its_environment_alone(tmp_path):
    """``main([...])`` from a program (argv given) neither pins BLAS threads nor turns
    OpenGL off for the process: the program may render afterwards."""
    out = tmp_path / "run.json"
    code = ("import os\nimport evvt_mj.cli\n"
            f"assert evvt_mj.cli.main(['simulate', '--duration', '0.05', '--json', {str(out)!r}]) == 0\n"
            "print(os.environ.get('MUJOCO_GL'), os.environ.get('OPENBLAS_NUM_THREADS'))\n")
    env = {k: v for k, v in os.environ.items()
           if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "OPENBLAS_NUM_THREADS",
                        "GOTO_NUM_THREADS", "OMP_NUM_THREADS")}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                       env=env)
    assert r.returncode == 0, r.stderr
    gl, blas = r.stdout.splitlines()[-1].split()
    assert gl != "disable" and blas == "None"


def test_no_rendering_leaves_a_users_backend_alone(monkeypatch):
    """A command that does not render imports mujoco without an OpenGL backend, unless
    the user chose one (or mujoco is already loaded: then it is too late to matter)."""
    from evvt_mj import _gl
    monkeypatch.setattr(_gl, "CHOSEN", "egl")
    monkeypatch.setenv("MUJOCO_GL", "egl")
    monkeypatch.delitem(sys.modules, "mujoco")
    assert _gl.no_rendering() and os.environ["MUJOCO_GL"] == "disable" and _gl.CHOSEN is None
    monkeypatch.setenv("MUJOCO_GL", "osmesa")                  # the user's own choice
    assert not _gl.no_rendering() and os.environ["MUJOCO_GL"] == "osmesa"
    monkeypatch.setitem(sys.modules, "mujoco", mujoco)
    monkeypatch.setattr(_gl, "CHOSEN", "egl")
    assert not _gl.no_rendering() and os.environ["MUJOCO_GL"] == "osmesa"


def test_rendering_commands_keep_an_opengl_backend():
    from evvt_mj.cli import COMMANDS
    renders = {c.__name__.rsplit(".", 1)[-1] for c in COMMANDS if getattr(c, "RENDERS", False)}
    assert renders == {"animate", "view", "reproduce"}


def test_pin_blas_threads_only_before_numpy_and_unless_the_user_chose():
    from evvt_mj.cli import pin_blas_threads
    env = {"PATH": "/usr/bin"}
    assert pin_blas_threads(env, modules={}) and env["OPENBLAS_NUM_THREADS"] == "1"
    for var in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"):
        env = {var: "4"}
        assert not pin_blas_threads(env, modules={}) and env == {var: "4"}
    env = {}
    assert not pin_blas_threads(env, modules={"numpy": object()}) and env == {}


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="counts threads in /proc")
def test_evvt_runs_openblas_on_one_thread():
    """The command's process (and its workers) has no OpenBLAS worker thread."""
    code = ("import os, sys\nimport evvt_mj.cli\n"
            "sys.argv = ['evvt', 'params', '--dump', '--preset', 'paper']\n"
            "import contextlib, io\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    evvt_mj.cli.main()\n"
            "import numpy, scipy.linalg\n"
            "print(os.environ.get('OPENBLAS_NUM_THREADS'), len(os.listdir('/proc/self/task')))\n")
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["1", "1"]


def test_validate_json(tmp_path, monkeypatch, capsys):
    from evvt_mj import validate
    monkeypatch.setattr(validate, "ALL_CHECKS", (validate.check_paper_transfer_functions,
                                                 validate.check_reflected_inertia))
    out = tmp_path / "v.json"
    assert main(["validate", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    head = text.splitlines()[0].split()
    assert head == ["check", "reference", "model", "unit", "error", "tol", "kind", "verdict",
                    "quantity"]
    assert "abs = |model - reference|" in text and "rel = |model - reference| / scale" in text
    a01 = next(ln for ln in text.splitlines() if "A[0,1]" in ln)
    assert "-23020" in a01 and " 1/s^2 " in a01 and " rel " in a01
    doc = json.loads(out.read_text())
    assert doc["passed"] and {"check", "quantity", "reference", "model", "unit", "kind", "scale",
                              "error", "tolerance", "verdict"} <= set(doc["rows"][0])


def test_validate_fails_with_status_1(monkeypatch):
    from evvt_mj import validate
    monkeypatch.setattr(validate, "ALL_CHECKS",
                        (lambda: [validate.Row("x", "y", 1.0, 2.0, 1.0, 0.1, "deg")],))
    assert main(["validate"]) == 1


def test_simulate_writes_json_csv_plot(tmp_path):
    import json
    from evvt_mj.cli import main
    js, cs, pn = tmp_path / "r.json", tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(["simulate", "--controller", "pdff", "--plant", "analytic", "--rpm", "2000",
               "--samples-per-cycle", "8", "--json", str(js), "--csv", str(cs), "--plot", str(pn)])
    assert rc == 0
    doc = json.loads(js.read_text())
    for k in ("t_s", "reference_deg", "phase_deg", "measured_deg", "command_deg_s",
              "cycle_end_error_deg", "params"):
        assert k in doc
    assert len(doc["cycle_end_error_deg"]) == 4
    assert doc["params"]["sensor"]["slots"] == 8 and doc["rpm"] == 2000.0
    assert cs.stat().st_size > 0 and pn.stat().st_size > 1000
    # one name per quantity: every trajectory column of the JSON is the CSV's column of
    # the same name, value for value, and every key has its unit
    import csv
    with open(cs, newline="") as f:
        rows = list(csv.DictReader(f))
    for k in ("t_s", "reference_deg", "phase_deg", "measured_deg", "command_deg_s", "crank_deg"):
        assert [float(r[k]) for r in rows] == pytest.approx(doc[k], nan_ok=True), k
    assert set(doc["events"]) == {"t_s", "phase_deg", "measured_deg"}
    assert "t" not in doc and "command" not in doc and "command_unit" not in doc
    assert {"t_s", "command_deg_s", "cycle_end_t_s"} <= set(doc["units"])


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
    cap = capsys.readouterr()
    assert "status: infeasible" not in cap.out      # said once, on stderr, with what to try
    err = cap.err.strip().splitlines()
    assert len(err) == 1 and err[0].count("infeasible:") == 2 and "try a larger --ybar" in err[0]


def test_design_occ_without_json_prints_the_design(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["design-occ", "--plant", "bench", "--ybar", "306"]) == 0
    out = capsys.readouterr().out
    assert "status: converged" in out and "largest difference to" in out and "wrote" not in out
    assert list(tmp_path.iterdir()) == []


def test_design_occ_on_a_plant_it_cannot_design_for_is_exit_1(tmp_path, capsys):
    """The short PRBS's identified plant has an uncontrollable unstable mode: the run
    failed (exit 1, what to try), not a bad argument (exit 2); nothing written."""
    js = tmp_path / "occ.json"
    assert main(["design-occ", "--plant", "identified", "--prbs-order", "9", "--quiet",
                 "--json", str(js)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not stabilisable" in err[0] and "try" in err[0], err
    assert not js.exists()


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
    from evvt_mj.ident.experiment import markov_output_count
    from evvt_mj.studies.benchdata import TABLE5
    for rpm in (1000, 1500):
        assert markov_output_count(None, TABLE5[rpm]["prbs_order"], float(rpm), 4) == \
            (TABLE5[rpm]["markov"], False)
    n, lowered = markov_output_count(None, 9, 1500.0, 4)
    assert lowered and 2 <= n < 100
    assert markov_output_count(25, 9, 1500.0, 4) == (25, False)
    with pytest.raises(ValueError, match=r"^n_markov_output = 100: .*use at most"):
        markov_output_count(100, 9, 1500.0, 4)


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


# --- one CLI: help, params files, progress, reproduce all, animate, view (issue 5) --------

COMMANDS = ("model", "validate", "simulate", "identify", "linearize", "design-occ", "reproduce", "params",
            "sweep", "animate", "view")


def test_help_lists_every_subcommand_with_its_purpose(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for name in COMMANDS:
        assert re.search(rf"^\s+{re.escape(name)}\s+\S", out, re.M), name   # name + purpose


@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_subcommand_help_exits_0_and_documents_every_option(cmd, capsys):
    from evvt_mj.cli import build_parser
    with pytest.raises(SystemExit) as e:
        main([cmd, "--help"])
    assert e.value.code == 0
    assert f"usage: evvt {cmd}" in capsys.readouterr().out
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for action in sub.choices[cmd]._actions:
        assert action.help, f"{cmd} {action.option_strings}: no help text"


def test_defaults_are_shown_where_not_written_out(capsys):
    with pytest.raises(SystemExit):
        main(["animate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "(default: 640)" in out and "(default: ring)" in out and "default: None" not in out


@pytest.mark.parametrize("args, needle", [
    (["simulate", "--rpm", "-1"], "--rpm"),
    (["animate", "--width", "0", "--out", "a.mp4"], "--width"),
    (["animate", "--frame", "side", "--out", "a.mp4"], "--frame"),
    (["view", "--slowmo", "-2"], "--slowmo"),
    (["params", "--preset", "race", "--dump"], "--preset"),
    (["reproduce", "all"], "--out"),
    (["frobnicate"], "frobnicate"),
])
def test_bad_arguments_one_line_exit_2(args, needle, capsys):
    with pytest.raises(SystemExit) as e:
        main(args)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


def test_bad_arguments_exit_2_in_a_subprocess():
    r = subprocess.run([sys.executable, "-m", "evvt_mj.cli", "animate", "--fps", "x", "--out",
                        "a.gif"], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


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


def test_simulate_params_file_applied_and_options_override(tmp_path):
    part = tmp_path / "part.toml"
    part.write_text('preset = "bench"\n[engine]\nrpm = 2000\n[sensor]\nslots = 8\n'
                    '[cam]\nfriction_torque = 1.5\n')
    js = tmp_path / "s.json"
    assert main(["simulate", "--params", str(part), "--controller", "p-bench", "--plant",
                 "analytic", "--duration", "0.2", "--json", str(js)]) == 0
    doc = json.loads(js.read_text())
    assert doc["preset"] == "bench" and doc["params_file"] == str(part)
    assert doc["params"]["cam"]["friction_torque"] == 1.5
    assert doc["params"]["engine"]["rpm"] == 2000.0 and doc["rpm"] == 2000.0   # file's rpm runs
    assert doc["params"]["sensor"]["slots"] == 8 and doc["samples_per_cycle"] == 8
    # explicit options override the file, the rest of the file stays
    assert main(["simulate", "--params", str(part), "--controller", "p-bench", "--plant",
                 "analytic", "--duration", "0.2", "--rpm", "1000", "--samples-per-cycle", "16",
                 "--json", str(js)]) == 0
    doc = json.loads(js.read_text())
    assert doc["rpm"] == 1000.0 and doc["params"]["engine"]["rpm"] == 1000.0
    assert doc["params"]["sensor"]["slots"] == 16 and doc["params"]["cam"]["friction_torque"] == 1.5


def test_model_params_file_and_preset_base(tmp_path):
    f = tmp_path / "g.toml"
    f.write_text("[gears]\nsun_teeth = 24\nring_teeth = 72\nplanet_teeth = 24\n")
    out = tmp_path / "m.xml"
    assert main(["model", "--params", str(f), "--planets", "1", "--export", str(out)]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).neq == 2            # 1 planet x 2 meshes


@pytest.mark.parametrize("text, needle", [
    ("[motor]\nresistance = -1.0\n", "motor.resistance = -1.0: must be a finite number > 0"),
    ("[motr]\nx = 1\n", "motr: unknown key"),
    ("[motor\n", "not valid TOML"),
])
@pytest.mark.parametrize("cmd", [["simulate", "--json", "x.json"], ["model", "--export", "x.xml"],
                                 ["identify", "--rpm", "1500", "--json", "x.json"]])
def test_bad_params_file_is_one_line_exit_2(cmd, text, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "params.toml").write_text(text)
    assert main([*cmd, "--params", "params.toml"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"evvt {cmd[0]}: error: params.toml: ")
    assert needle in err[0]
    assert not (tmp_path / "x.json").exists() and not (tmp_path / "x.xml").exists()


def test_design_occ_params_only_with_identified(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["design-occ", "--params", "p.toml", "--json", "x.json"]) == 2
    assert "--params p.toml: only with --plant identified" in capsys.readouterr().err


def test_reproduce_lines_when_not_a_tty(tmp_path, monkeypatch, capsys):
    from evvt_mj.studies import simstudy

    def fake(out, plant="mujoco", log=print):
        log("sim-study: 4 runs")
        log("  [1/4] run: 1.0 s")
        return {"rms_difference_deg": {"table2": 0.5, "table3": 0.7}}
    monkeypatch.setattr(simstudy, "reproduce", fake)
    assert main(["reproduce", "sim-study", "--out", str(tmp_path)]) == 0
    cap = capsys.readouterr()
    assert cap.out.splitlines() == ["sim-study: 4 runs", "  [1/4] run: 1.0 s",
                                    "RMS difference to the paper: Table 2 0.50 deg, Table 3 0.70 deg"]
    assert cap.err == ""                                  # no bar off a terminal
    assert main(["reproduce", "sim-study", "--out", str(tmp_path), "--quiet"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "RMS difference to the paper: Table 2 0.50 deg, Table 3 0.70 deg"]


def _fake_animation(monkeypatch, fail=None):
    import types
    from pathlib import Path
    mod = types.ModuleType("evvt_mj.render.animation")
    mod.calls = []

    def animate(trajectory, out, params=None, progress=None, **kw):
        mod.calls.append(dict(trajectory=trajectory, out=out, params=params, **kw))
        if fail:
            raise fail
        for k in range(4):
            if progress:
                progress(k + 1, 4)
        Path(out).write_bytes(b"video")
        return types.SimpleNamespace(path=Path(out), frames=4, render_ms_per_frame=1.5,
                                     total_s=0.25)
    mod.animate = animate
    mod.check_trajectory = lambda trajectory: None
    monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", mod)
    return mod


def test_reproduce_all_cli_writes_index(tmp_path, monkeypatch, capsys):
    from pathlib import Path
    from evvt_mj.studies import benchreport, reproduce_all, simstudy

    def study(files, result):
        def run(out, log=print, **kw):
            Path(out).mkdir(parents=True)
            for f in files:
                (Path(out) / f).write_text("x")
            log("  [1/1] run: 1.0 s")
            return result
        return run
    monkeypatch.setattr(simstudy, "reproduce", study(
        ("report.md", "results.json", "fig6.png", "fig7.png"),
        {"rms_difference_deg": {"table2": 0.123, "table3": 0.456}}))
    monkeypatch.setattr(benchreport, "reproduce", study(
        ("report.md", "results.json", "table6.png"),
        {"summary": {"rise_ratio": 1.6}, "figures": {"table6": "table6.png"}}))
    monkeypatch.setattr(reproduce_all, "showcase_run", lambda: ("trajectory", "params"))
    _fake_animation(monkeypatch)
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
    for link in ("(sim-study/report.md)", "(bench/report.md)", "(sim-study/fig6.png)",
                 "(bench/table6.png)", "(animation.mp4)"):
        assert link in text, link


def test_reproduce_all_rejects_plant(tmp_path, capsys):
    assert main(["reproduce", "all", "--plant", "analytic", "--out", str(tmp_path / "x")]) == 2
    assert "--plant analytic: only for sim-study" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_animate_simulates_and_renders_with_the_options(tmp_path, monkeypatch, capsys):
    mod = _fake_animation(monkeypatch)
    out = tmp_path / "a.mp4"
    assert main(["animate", "--controller", "pd", "--plant", "analytic", "--duration", "0.1",
                 "--out", str(out), "--width", "320", "--height", "240", "--fps", "12",
                 "--slowmo", "4", "--frame", "world", "--no-plot"]) == 0
    cap = capsys.readouterr()
    assert cap.out.strip().splitlines()[-2:] == [
        f"wrote {out}", "4 frames (0.3 s at 12 fps, 4 times slower than the run), 1.5 ms per "
        "frame (render), 0.2 s in total"]
    assert cap.err == ""                                  # no progress bar off a terminal
    (call,) = mod.calls
    assert (call["width"], call["height"], call["fps"], call["slowmo"], call["frame"],
            call["plot"]) == (320, 240, 12.0, 4.0, "world", False)
    assert call["params"].sensor.slots == 4 and len(call["trajectory"]) == 21


def test_simulate_npz_then_animate_from(tmp_path, monkeypatch, capsys):
    from evvt_mj.params.groups import EVVTParams
    from evvt_mj.params.presets import bench
    js, npz = tmp_path / "s.json", tmp_path / "s.npz"
    assert main(["simulate", "--controller", "p-bench", "--plant", "analytic", "--duration", "0.1",
                 "--samples-per-cycle", "8", "--json", str(js), "--npz", str(npz)]) == 0
    mod = _fake_animation(monkeypatch)
    assert main(["animate", "--from", str(npz), "--out", str(tmp_path / "a.gif")]) == 0
    (call,) = mod.calls
    assert call["params"] == bench(sensor__slots=8)
    assert call["trajectory"].meta["controller_name"] == "p-bench"
    assert EVVTParams.from_dict(call["trajectory"].meta["params"]) == call["params"]
    assert (call["width"], call["height"], call["fps"], call["frame"], call["plot"]) == (
        640, 480, 30.0, "ring", True)
    capsys.readouterr()
    # run options do not apply to a saved run; a missing file is a one-line error
    assert main(["animate", "--from", str(npz), "--rpm", "1000", "--out", "a.gif"]) == 2
    assert "--rpm cannot be combined" in capsys.readouterr().err
    assert main(["animate", "--from", str(tmp_path / "no.npz"), "--out", "a.gif"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_animate_bad_extension_exit_2(tmp_path, monkeypatch, capsys):
    _fake_animation(monkeypatch)
    assert main(["animate", "--out", str(tmp_path / "a.avi")]) == 2
    assert "must end in .mp4 or .gif" in capsys.readouterr().err


@pytest.mark.parametrize("fail", ["runtime", "import"])
def test_animate_without_renderer_exit_1_one_line(fail, tmp_path, monkeypatch, capsys):
    if fail == "runtime":
        _fake_animation(monkeypatch, fail=RuntimeError("no OpenGL backend (MUJOCO_GL=egl):\n"
                                                       "install libegl1"))
    else:
        monkeypatch.setitem(sys.modules, "evvt_mj.render.animation", None)
    assert main(["animate", "--plant", "analytic", "--duration", "0.05", "--out",
                 str(tmp_path / "a.mp4")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("evvt animate: ")
    if fail == "runtime":
        assert err[0] == "evvt animate: no OpenGL backend (MUJOCO_GL=egl): install libegl1"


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
    monkeypatch.setattr(mujoco.viewer, "launch_passive",
                        lambda m, d, **kw: contextlib.nullcontext(v))
    f = tmp_path / "p.toml"
    f.write_text('preset = "bench"\n')
    assert main(["view", "--controller", "occ-bench", "--params", str(f), "--slowmo", "0.01"]) == 0
    assert v.syncs == 3 and "bench preset" in capsys.readouterr().out


def test_paper_law_on_the_bench_preset_warns(tmp_path, capsys):
    from evvt_mj.cli import main
    rc = main(["simulate", "--controller", "occ", "--preset", "bench", "--duration", "0.1",
               "--json", str(tmp_path / "r.json")])
    assert rc == 0
    assert "designed for the simulation plant (40)" in capsys.readouterr().err


def test_simulate_warns_on_stderr_when_the_run_sits_on_a_stop(tmp_path, capsys):
    js = tmp_path / "s.json"
    assert main(["simulate", "--reference", "step", "--centre", "30", "--amplitude", "30",
                 "--duration", "1", "--json", str(js)]) == 0
    captured = capsys.readouterr()
    warn = [x for x in captured.err.splitlines() if "warning" in x]
    assert any("advance end stop" in x for x in warn) and any("phasing range" in x for x in warn)
    assert "health: at the retard stop" in captured.out
    assert json.loads(js.read_text())["health"]["at_advance_stop_share"] > 0.5


def test_simulate_run_that_fails_is_exit_1_one_line_and_writes_nothing(tmp_path, capsys):
    pf = tmp_path / "p.toml"
    pf.write_text("preset = \"paper\"\n[governor]\nki = 1e9\n[motor]\nvoltage_limit = 1e9\n")
    js = tmp_path / "s.json"
    assert main(["simulate", "--params", str(pf), "--json", str(js)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("evvt simulate: the run failed: MuJoCo warning")
    assert "mjWARN_BADQACC" in err[0] and not js.exists()


def test_paper_preset_cold_oil_same_from_options_and_from_a_file(tmp_path):
    """--oil-temp on the paper preset acts as the same value in a --params file does."""
    pf = tmp_path / "cold.toml"
    pf.write_text('preset = "paper"\n[oil]\ntemperature_c = -20.0\n')
    docs = []
    for extra in (["--oil-temp", "-20"], ["--params", str(pf)]):
        js = tmp_path / f"{len(docs)}.json"
        assert main(["simulate", "--duration", "0.1", "--json", str(js)] + extra) == 0
        docs.append(json.loads(js.read_text()))
    assert docs[0]["params"] == docs[1]["params"]
    assert docs[0]["phase_deg"] == docs[1]["phase_deg"]
    assert docs[0]["params"]["oil"]["temperature_c"] == -20.0


def test_validate_envelope_prints_the_operating_point(monkeypatch, capsys, tmp_path):
    from evvt_mj import validate
    from evvt_mj.params.presets import paper
    monkeypatch.setattr(validate.envelope, "envelope_points",
                        lambda: iter([("paper 30/60/15 x3 1500 rpm", paper(), 1500.0)]))
    js = tmp_path / "v.json"
    code = main(["validate", "--envelope", "--json", str(js)])
    out = capsys.readouterr().out
    assert "operating point" in out and "paper 30/60/15 x3 1500 rpm" in out
    doc = json.loads(js.read_text())
    assert doc["envelope"] and all(r["point"] == "paper 30/60/15 x3 1500 rpm" for r in doc["rows"])
    assert code == (0 if doc["passed"] else 1)
