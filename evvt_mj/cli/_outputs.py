# evvt_mj.cli._outputs: the output files of a command, checked before its run and written
# together at its end.
"""Every ``evvt`` command handles its output paths the same way:

1. **Before the run** (:meth:`Outputs.check`): each path is checked: not given twice,
   not an existing folder (or, for a folder output, not an existing file), every name in
   it within the file system's limit (255 bytes), its folder either exists and takes the
   very temporary file the output will be written to (:func:`evvt_mj.fileio.temp_file`),
   or can be created (the nearest existing folder above it takes a new file).  A bad path is a bad argument: one line, exit status 2, and
   nothing has run.
2. **At the end** (:meth:`Outputs.write`): the missing folders are created, each said
   once (``created folder out/``); every output is written to a temporary name beside
   its target; only when all of them are written are they renamed to their names (each
   ``wrote PATH``).  If one fails, the temporary files and the folders created are
   removed, no output is left behind, and the error names the path: exit status 1.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

__all__ = ["RunFailed", "OutputError", "Outputs", "ensure_folder", "FIGURE_FORMATS"]

#: Extensions of a figure output (none: PNG), as :func:`evvt_mj.render.figures.save`.
FIGURE_FORMATS = ("", ".png", ".svg", ".pdf")


class RunFailed(Exception):
    """A run that failed (not a bad argument): the CLI prints it on one line, exit 1.
    The message says what failed and what to try."""


class OutputError(OSError):
    """An output that could not be written; its message names the path (exit 1)."""


def _probe(folder: Path, target: Path | None = None, suffix: str | None = None) -> str | None:
    """None if a new file can be created in the existing ``folder``, else why not; with
    ``target`` (a file in ``folder``) the file created is the real temporary name of
    ``target`` (:func:`evvt_mj.fileio.temp_file`), so a name the file system cannot hold
    fails here, before the run."""
    from ..fileio import temp_file

    try:
        tmp = temp_file(target if target is not None else folder / ".evvt-probe", suffix=suffix)
    except OSError as e:
        return e.strerror or type(e).__name__
    os.unlink(tmp)
    return None


def _existing_ancestor(path: Path) -> Path:
    p = path.parent
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def _check_path(flag: str, path: Path, folder: bool, suffix: str | None = None) -> None:
    from ..fileio import name_too_long

    long = name_too_long(os.path.abspath(path))
    if long:
        raise ValueError(f"{flag} {path}: {long}")
    if folder:
        if path.exists() and not path.is_dir():
            raise ValueError(f"{flag} {path}: is a file, not a folder")
        if path.is_dir():
            why = _probe(path)
            if why:
                raise ValueError(f"{flag} {path}: cannot write in this folder ({why})")
            return
        base = _existing_ancestor(path)
    else:
        if path.is_dir():
            raise ValueError(f"{flag} {path}: is a folder; give a file name")
        if path.parent.is_dir():
            why = _probe(path.parent, path, suffix)
            if why:
                raise ValueError(f"{flag} {path}: cannot write in {path.parent} ({why})")
            return
        base = _existing_ancestor(path)
    if not base.is_dir():
        raise ValueError(f"{flag} {path}: {base} is a file, not a folder")
    why = _probe(base)
    if why:
        raise ValueError(f"{flag} {path}: cannot create folders in {base} ({why})")


def ensure_folder(folder, say: Callable[[str], None] = print) -> list[Path]:
    """Create ``folder`` and its missing parents, saying ``created folder X`` for the
    topmost one created; returns the folders created (topmost first)."""
    folder = Path(folder)
    missing = []
    p = folder
    while not p.exists() and p != p.parent:
        missing.append(p)
        p = p.parent
    if not missing:
        return []
    folder.mkdir(parents=True, exist_ok=True)
    say(f"created folder {missing[-1]}")
    return missing[::-1]


class Outputs:
    """The output paths of one command, by option flag.

    Examples
    --------
    >>> outs = Outputs()
    >>> outs.add("--json", None)           # not given: ignored
    >>> outs.check()                       # before the run: ValueError for a bad path
    >>> outs.write({})                     # after it: {flag: writer(tmp_path)}
    []
    """

    def __init__(self):
        self.files: dict[str, Path] = {}
        self.folders: dict[str, Path] = {}
        self.formats: dict[str, tuple] = {}

    def add(self, flag: str, path, folder: bool = False, formats: tuple | None = None) -> None:
        """Register ``path`` (None: the option was not given) for option ``flag``;
        ``folder``: the output is a folder the command fills; ``formats``: the
        extensions it may end in (``(".png", ".svg", ".pdf")``; ``""`` first: none is
        allowed and means the second)."""
        if path is None:
            return
        text = str(path)
        if not folder and text.endswith(("/", "\\")):
            # Path() drops a trailing separator: "bad/" would become a file named "bad"
            raise ValueError(
                f"{flag} {text}: names a folder (ends in a separator); give a file name"
            )
        (self.folders if folder else self.files)[flag] = Path(path)
        if formats:
            self.formats[flag] = tuple(formats)

    def __bool__(self):
        return bool(self.files or self.folders)

    def check(self) -> None:
        """Raise ValueError ``FLAG PATH: what is wrong`` for the first bad path."""
        seen = {}
        for flag, path in list(self.files.items()) + list(self.folders.items()):
            key = os.path.abspath(path)
            if key in seen:
                raise ValueError(f"{flag} {path}: the same path as {seen[key]}")
            seen[key] = flag
            fmts = self.formats.get(flag)
            if fmts and path.suffix.lower() not in fmts:
                raise ValueError(f"{flag} {path}: must end in {' or '.join(f for f in fmts if f)}")
            _check_path(
                flag,
                path,
                folder=flag in self.folders,
                suffix=self._tmp_suffix(flag) if flag in self.files else None,
            )

    def _tmp_suffix(self, flag: str) -> str:
        suffix = self.files[flag].suffix
        fmts = self.formats.get(flag)
        if not suffix and fmts and fmts[0] == "" and len(fmts) > 1:
            return fmts[1]  # no extension: the default format's
        return suffix

    def make_folders(self, say: Callable[[str], None] = print) -> list[Path]:
        """Create the folder outputs (and the folders of the file outputs) now, each
        said once; for commands that fill a folder as they run."""
        made = []
        for path in self.folders.values():
            made += ensure_folder(path, say)
        return made

    def write(self, writers: dict, say: Callable[[str], None] = print) -> list[Path]:
        """Write every output: ``writers[flag](tmp)`` writes the file of ``flag`` to the
        temporary path ``tmp`` (same folder and extension as the target).  All are
        written before any is renamed; on an error nothing is left behind and an
        :class:`OutputError` names the path."""
        made: list[Path] = []
        tmps: dict[str, str] = {}
        done: list[Path] = []
        notes: list[str] = []  # said once everything is written
        try:
            for flag, path in self.files.items():
                if flag not in writers:
                    continue
                made += ensure_folder(path.parent, notes.append)
                from ..fileio import temp_file

                tmp = temp_file(path, suffix=self._tmp_suffix(flag))
                tmps[flag] = tmp
                try:
                    writers[flag](tmp)
                except OSError as e:
                    raise OutputError(
                        f"{flag} {path}: cannot write it ({e.strerror or e})"
                    ) from None
            from ..fileio import publish

            for flag, tmp in tmps.items():
                path = self.files[flag]
                try:
                    publish(tmp, path)
                except OSError as e:
                    raise OutputError(
                        f"{flag} {path}: cannot write it ({e.strerror or e})"
                    ) from None
                done.append(path)
        except BaseException:
            for tmp in tmps.values():
                if os.path.exists(tmp):
                    os.unlink(tmp)
            if not done:
                for folder in reversed(made):
                    try:
                        folder.rmdir()
                    except OSError:
                        pass
            raise
        for line in notes + [f"wrote {path}" for path in done]:
            say(line)
        return done
