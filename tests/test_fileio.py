"""Files a user names (evvt_mj.fileio, evvt_mj.cli._outputs): any legal name works, the
temporary names fit the file system, a name that cannot work is refused before the run,
and a folder that one process fills is locked against a second."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from evvt_mj.cli import main
from evvt_mj.fileio import (
    TEMP_MARK,
    FolderBusy,
    FolderLock,
    atomic_write,
    name_max,
    temp_file,
    temp_target,
)

#: Fast run options: the analytic twin, a short run.
FAST = ["--plant", "analytic", "--controller", "pd", "--duration", "0.2"]


def _name(n_bytes: int, ext: str, char: str = "a") -> str:
    """A file name of exactly ``n_bytes`` bytes ending in ``ext`` (``char`` may be
    multi-byte; the stem is padded with 'a' to the exact length)."""
    stem_bytes = n_bytes - len(ext.encode())
    stem = ""
    while len((stem + char).encode()) <= stem_bytes:
        stem += char
    stem += "a" * (stem_bytes - len(stem.encode()))
    name = stem + ext
    assert len(name.encode()) == n_bytes
    return name


def _listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize("n", [8, 40, 200, 240, 247, 250, 254, 255])
@pytest.mark.parametrize("ext", [".json", ".npz", ""])
@pytest.mark.parametrize("char", ["a", "\u00e9", "\u6c34"])  # 1, 2 and 3 UTF-8 bytes
def test_a_temporary_name_fits_and_keeps_the_extension(tmp_path, n, ext, char):
    target = tmp_path / _name(n, ext, char)
    tmp = Path(temp_file(target))
    assert tmp.parent == tmp_path and tmp.exists()
    assert len(os.fsencode(tmp.name)) <= name_max(tmp_path) == 255
    assert tmp.name.startswith(".") and TEMP_MARK in tmp.name and tmp.name.endswith(ext)
    assert tmp.name[1:].startswith(target.name[:10])  # whose it is, at a glance
    nested = Path(temp_file(tmp))  # a temporary file of a temporary file
    assert len(os.fsencode(nested.name)) <= 255 and nested.name.endswith(ext)


@pytest.mark.parametrize("name", ["results.csv", "summary.md", "lines_rise_s.png", "sweep"])
def test_a_temporary_name_says_whose_it_is(tmp_path, name):
    assert temp_target(Path(temp_file(tmp_path / name)).name) == name
    assert temp_target(name) is None and temp_target(f".{name}.bak") is None


def test_atomic_write_takes_a_name_of_255_bytes(tmp_path):
    target = tmp_path / _name(255, ".txt", "\u00e9")
    atomic_write(target, lambda f: f.write("x"))
    assert target.read_text() == "x" and _listing(tmp_path) == [target.name]


def _cli(args, capsys) -> tuple[int, str]:
    code = main(args)
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    "flag,ext",
    [("--json", ".json"), ("--csv", ".csv"), ("--npz", ".npz"), ("--plot", ".png"), ("--plot", "")],
)
def test_simulate_writes_every_output_under_a_255_byte_name(tmp_path, capsys, flag, ext):
    """The temporary name (once .NAME.part.XXXXXXXX.EXT, over the limit for a long NAME)
    is shortened; the writer's own temporary file inside it too."""
    target = tmp_path / _name(255, ext)
    code, err = _cli(["simulate", *FAST, flag, str(target)], capsys)
    assert code == 0, err
    assert _listing(tmp_path) == [target.name] and target.stat().st_size > 0


def test_other_commands_write_under_a_255_byte_name(tmp_path, capsys):
    for args in (["params", "--dump"], ["model", "--export"]):
        ext = ".toml" if args[0] == "params" else ".xml"
        target = tmp_path / args[0] / _name(255, ext)
        code, err = _cli([*args, str(target)], capsys)
        assert code == 0, err
        assert _listing(target.parent) == [target.name]


@pytest.mark.slow
def test_design_occ_writes_under_a_255_byte_name(tmp_path, capsys):
    j, p = tmp_path / _name(255, ".json"), tmp_path / _name(255, ".png", "b")
    code, err = _cli(["design-occ", "--json", str(j), "--plot", str(p)], capsys)
    assert code == 0, err
    assert _listing(tmp_path) == sorted([j.name, p.name])


@pytest.mark.parametrize(
    "args,ext",
    [
        (["simulate", *FAST, "--json"], ".json"),
        (["simulate", *FAST, "--plot"], ".png"),
        (["params", "--dump"], ".toml"),
        (["model", "--export"], ".xml"),
        (["design-occ", "--json"], ".json"),
        (["linearize", "--json"], ".json"),
        (["validate", "--json"], ".json"),
        (["identify", "--rpm", "1500", "--json"], ".json"),
    ],
)
def test_a_name_over_the_limit_is_exit_2_before_the_run(tmp_path, capsys, monkeypatch, args, ext):
    """256 bytes: one line naming the rule, exit 2, nothing run (the slow commands would
    take minutes: they are refused in well under a second) and nothing written."""
    monkeypatch.chdir(tmp_path)
    target = tmp_path / _name(256, ext)
    t0 = time.perf_counter()
    code, err = _cli([*args, str(target)], capsys)
    assert code == 2 and time.perf_counter() - t0 < 2.0
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "is 256 bytes; the file system allows 255" in lines[0], lines
    assert _listing(tmp_path) == []


def test_a_folder_name_over_the_limit_is_exit_2(tmp_path, capsys):
    for args in (
        ["simulate", *FAST, "--json", str(tmp_path / ("d" * 256) / "s.json")],
        ["sweep", "spec.toml", "--out", str(tmp_path / ("d" * 256))],
        ["reproduce", "sim-study", "--out", str(tmp_path / ("d" * 256))],
    ):
        (tmp_path / "spec.toml").write_text('[run]\ncontroller = "pd"\n')
        os.chdir(tmp_path)
        code, err = _cli(args, capsys)
        assert code == 2 and "is 256 bytes" in err, (args, err)
    assert _listing(tmp_path) == ["spec.toml"]


# -- FolderLock -------------------------------------------------------------------------------


def test_a_folder_lock_refuses_a_second_holder_and_names_the_first(tmp_path):
    out = tmp_path / "new" / "o"
    with FolderLock(out, what="a sweep") as lock:
        assert lock.created == [tmp_path / "new", out]
        assert (out / ".evvt.lock").read_text() == f"{os.getpid()}\n"
        with pytest.raises(FolderBusy) as e:
            FolderLock(out, what="a sweep").acquire()
        msg = str(e.value)
        assert isinstance(e.value, ValueError)  # the command line's exit 2
        assert f"--out {out}: a sweep (process id {os.getpid()}) is running" in msg
        assert str(out / ".evvt.lock") in msg
    FolderLock(out).acquire().release()  # released: taken again
    assert _listing(out) == [".evvt.lock"]  # the lock file stays


def test_a_lock_that_made_its_folder_removes_it_when_asked(tmp_path):
    lock = FolderLock(tmp_path / "a" / "b").acquire()
    lock.release(remove=True)
    assert _listing(tmp_path) == []
    (tmp_path / "kept").mkdir()
    lock = FolderLock(tmp_path / "kept").acquire()
    lock.release(remove=True)
    assert _listing(tmp_path / "kept") == []
    FolderLock(tmp_path / "kept").acquire().release()
    lock = FolderLock(tmp_path / "kept").acquire()  # a lock file it did not create
    lock.release(remove=True)
    assert _listing(tmp_path / "kept") == [".evvt.lock"]


def _hold(folder: Path):
    """Another process holding ``folder``'s lock until its stdin closes."""
    code = (
        "import sys; from evvt_mj.fileio import FolderLock; "
        f"l = FolderLock({str(folder)!r}).acquire(); print('held', flush=True); "
        "sys.stdin.read()"
    )
    p = subprocess.Popen(
        [sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert p.stdout.readline().strip() == "held"
    return p


def test_the_lock_goes_with_its_process_even_when_killed(tmp_path):
    p = _hold(tmp_path)
    with pytest.raises(FolderBusy, match=f"process id {p.pid}"):
        FolderLock(tmp_path).acquire()
    p.kill()  # SIGKILL: no cleanup ran
    p.wait()
    FolderLock(tmp_path).acquire().release()


def test_reproduce_into_a_folder_in_use_is_exit_2_at_once(tmp_path):
    """Two studies into one folder would leave a mix of both runs' files."""
    p = _hold(tmp_path / "out")
    try:
        t0 = time.monotonic()
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "evvt_mj.cli",
                "reproduce",
                "sim-study",
                "--out",
                str(tmp_path / "out"),
                "--quiet",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        took = time.monotonic() - t0
    finally:
        p.stdin.close()
        p.wait()
    assert r.returncode == 2, r
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and f"process id {p.pid}" in err[0] and ".evvt.lock" in err[0], err
    assert took < 15 and _listing(tmp_path / "out") == [".evvt.lock"]
