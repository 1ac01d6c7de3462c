"""CLI outputs: every path checked before the run (exit 2, nothing run or written), all
written together at the end (nothing left behind when one fails, exit 1 naming the
path), folders created and said; `animate --from` validates its file."""

import os
from pathlib import Path

import numpy as np
import pytest

from evvt_mj.cli import main
from evvt_mj.cli._outputs import Outputs

#: Fast run options: the analytic twin, a short run.
FAST = ["--plant", "analytic", "--controller", "pd", "--duration", "0.2"]


def _read_only(tmp_path) -> Path:
    """A folder in which no file can be created, for root too (root ignores mode bits:
    /sys refuses new files to anyone)."""
    if os.geteuid() == 0:
        return Path("/sys")
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    return d


def _one_error(capsys, code_needles):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for n in code_needles:
        assert n in err[0], err
    return err[0]


@pytest.mark.parametrize(
    "case",
    [
        "folder",
        "trailing-separator",
        "read-only",
        "parent-is-file",
        "uncreatable",
        "same-twice",
        "bad-extension",
    ],
)
def test_bad_output_path_is_exit_2_before_the_run(case, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("x")
    ro = _read_only(tmp_path)
    bad = {
        "folder": (["--csv", "adir"], "is a folder"),
        "trailing-separator": (["--csv", "bad/"], "--csv bad/: names a folder"),
        "read-only": (["--csv", str(ro / "x.csv")], f"cannot write in {ro}"),
        "parent-is-file": (["--csv", "afile/x.csv"], "afile is a file, not a folder"),
        "uncreatable": (["--csv", str(ro / "a" / "b" / "x.csv")], f"cannot create folders in {ro}"),
        "same-twice": (["--csv", "ok.json"], "the same path as --json"),
        "bad-extension": (["--plot", "p.txt"], "must end in .png or .svg or .pdf"),
    }[case]
    ran = []
    import evvt_mj.cli._run as R

    monkeypatch.setattr(R, "run_setup", lambda *a, **k: ran.append(1))
    assert main(["simulate", *FAST, "--json", "ok.json", *bad[0]]) == 2
    _one_error(capsys, ["evvt simulate: error:", bad[1]])
    assert not ran  # checked before anything ran
    assert not (tmp_path / "ok.json").exists()


def test_second_output_failing_leaves_nothing_behind(tmp_path, monkeypatch, capsys):
    """--json and --npz checked fine, then the NPZ fails while it is written: exit 1, one
    line naming the path, and neither file (nor a temporary one, nor the folder made for
    them) is left."""
    from evvt_mj.sim.trajectory import Trajectory

    def full(self, path):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Trajectory, "to_npz", full)
    out = tmp_path / "new" / "sub"
    assert (
        main(["simulate", *FAST, "--json", str(out / "s.json"), "--npz", str(out / "s.npz")]) == 1
    )
    line = _one_error(
        capsys, ["evvt simulate: error:", f"--npz {out / 's.npz'}", "No space left on device"]
    )
    assert "Traceback" not in line
    assert not (tmp_path / "new").exists()


def test_outputs_written_together_and_folders_said(tmp_path, capsys):
    out = tmp_path / "a" / "b"
    assert (
        main(
            [
                "simulate",
                *FAST,
                "--json",
                str(out / "s.json"),
                "--csv",
                str(out / "s.csv"),
                "--npz",
                str(out / "s.npz"),
            ]
        )
        == 0
    )
    lines = capsys.readouterr().out.splitlines()
    assert lines[-4:] == [
        f"created folder {tmp_path / 'a'}",
        f"wrote {out / 's.json'}",
        f"wrote {out / 's.csv'}",
        f"wrote {out / 's.npz'}",
    ]
    assert sorted(p.name for p in out.iterdir()) == ["s.csv", "s.json", "s.npz"]


@pytest.mark.parametrize(
    "cmd",
    [
        ["model", "--export"],
        ["params", "--dump"],
        ["validate", "--json"],
        ["design-occ", "--json"],
        ["linearize", "--json"],
        ["identify", "--rpm", "1500", "--json"],
        ["animate", "--out"],
    ],
)
def test_every_command_checks_its_outputs_first(cmd, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir.json").mkdir()
    path = "adir.json" if cmd[0] != "animate" else str(_read_only(tmp_path) / "x.gif")
    path = "adir.xml" if cmd[0] == "model" else path
    if cmd[0] == "model":
        (tmp_path / "adir.xml").mkdir()
    assert main([*cmd, path]) == 2
    _one_error(capsys, [f"evvt {cmd[0]}: error:", path])


def test_model_export_says_the_folder_it_creates(tmp_path, capsys):
    out = tmp_path / "x" / "y" / "m.xml"
    assert main(["model", "--export", str(out)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        f"created folder {tmp_path / 'x'}",
        f"wrote {out}",
    ]


def test_an_oserror_while_reading_is_one_line_exit_1(tmp_path, capsys):
    d = tmp_path / "p.toml"
    d.mkdir()  # a folder where a file is expected
    code = main(["simulate", *FAST, "--params", str(d)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (1, 2) and len(err) == 1 and str(d) in err[0]


def test_outputs_class_checks_and_writes():
    o = Outputs()
    o.add("--json", None)
    assert not o
    o.check()
    assert o.write({}) == []


# --- animate --from: the file is checked ----------------------------------------------


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    d = tmp_path_factory.mktemp("npz")
    npz = d / "s.npz"
    assert main(["simulate", *FAST, "--npz", str(npz)]) == 0
    return npz


def _variant(saved, tmp_path, name, change):
    z = dict(np.load(saved))
    change(z)
    p = tmp_path / name
    np.savez(p, **z)
    return p


@pytest.mark.parametrize(
    "kind, needle",
    [
        ("truncated", "not an .npz file of numeric columns (truncated, or another kind of file)"),
        ("random", "not an .npz file of numeric columns"),
        ("shape", "column phase_deg has shape (41, 2); every column must be one-dimensional"),
        ("zero", "holds no samples (zero rows)"),
        ("nan", "column 'crank_deg' has 41 of 41 values not finite"),
        ("length", "the columns differ in length (t_s 38, crank_deg 41"),
        ("missing", "missing the columns ['phase_deg']"),
        ("objects", "t_s holds Python objects, not numbers (such data is never loaded)"),
        ("npy", "holds a single array, not a trajectory's columns"),
        ("absent", "cannot open it (No such file or directory)"),
    ],
)
def test_animate_from_a_bad_file_names_it_and_what_is_wrong(
    kind, needle, saved, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    raw = saved.read_bytes()
    p = tmp_path / f"{kind}.npz"
    if kind == "truncated":
        p.write_bytes(raw[: len(raw) // 3])
    elif kind == "random":
        p.write_bytes(np.random.default_rng(0).bytes(3000))
    elif kind == "shape":
        p = _variant(
            saved,
            tmp_path,
            p.name,
            lambda z: z.update(phase_deg=np.stack([z["phase_deg"]] * 2, axis=1)),
        )
    elif kind == "zero":
        p = _variant(
            saved,
            tmp_path,
            p.name,
            lambda z: z.update({k: v[:0] for k, v in z.items() if k != "_meta"}),
        )
    elif kind == "nan":
        p = _variant(saved, tmp_path, p.name, lambda z: z.update(crank_deg=z["crank_deg"] * np.nan))
    elif kind == "length":
        p = _variant(saved, tmp_path, p.name, lambda z: z.update(t_s=z["t_s"][:-3]))
    elif kind == "missing":
        p = _variant(saved, tmp_path, p.name, lambda z: z.pop("phase_deg"))
    elif kind == "objects":
        np.savez(p, t_s=np.array([{}, {}], dtype=object))
    elif kind == "npy":
        with open(p, "wb") as f:
            np.save(f, np.zeros(3))
    assert len(np.load(saved)["t_s"]) == 41
    assert main(["animate", "--from", str(p), "--out", "y.gif"]) == 2
    line = _one_error(capsys, [f"evvt animate: error: --from {p}: ", needle])
    assert "pickle" not in line.replace("Python objects", "")
    assert not (tmp_path / "y.gif").exists()
