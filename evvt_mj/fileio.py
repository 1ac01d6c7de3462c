# evvt_mj.fileio: atomic file writing (temporary name, then rename), folder locks, strict JSON.
"""Write files so that a reader never sees half a file: write to a temporary file in
the target folder, then rename it over the target.

The temporary file's name (:func:`temp_file`) is ``.NAME.part.XXXXXXXX.EXT``: hidden,
beside its target, with the target's extension (writers choose the format by it), and
NAME shortened as far as needed for the whole to fit the file system's name limit
(:func:`name_max`, 255 bytes on Linux), so that every legal target name works, also one
of 255 bytes, and a temporary file of a temporary file still fits.

A folder that one process fills over a long run (a sweep, a study) is held with
:class:`FolderLock`: an OS lock (``flock``) on a file in it, released when the process
ends however it ends, so a second process on the same folder is refused at once and a
killed one never blocks its resume."""

from __future__ import annotations

import errno
import json
import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO

__all__ = [
    "atomic_write",
    "publish",
    "json_safe",
    "write_json",
    "temp_file",
    "name_max",
    "name_too_long",
    "temp_target",
    "FolderLock",
    "FolderBusy",
    "TEMP_MARK",
]

#: What every temporary file's name holds after its target's name (``.NAME.part.XXXXXXXX``).
TEMP_MARK = ".part."
#: Random characters of a temporary name (tempfile.mkstemp's).
_RANDOM = 8
#: Longest extension a temporary name keeps (longer ones are not formats any writer reads).
_MAX_SUFFIX = 16


def name_max(folder) -> int:
    """The longest file name [bytes] the file system of ``folder`` (or of its nearest
    existing parent) allows; 255 where it does not say."""
    p = Path(folder)
    while not os.path.isdir(p) and p != p.parent:  # isdir: False for a name too long
        p = p.parent
    try:
        return int(os.pathconf(p, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def name_too_long(path) -> str | None:
    """None if every component of ``path`` fits the file system's name limit, else
    which one does not (``NAME is N bytes; the limit here is 255``)."""
    path = Path(path)
    limit = name_max(path.parent)
    for part in path.parts:
        n = len(os.fsencode(part))
        if n > limit:
            short = part if len(part) <= 40 else part[:20] + "..." + part[-12:]
            return f"the name {short!r} is {n} bytes; the file system allows {limit}"
    return None


def _temp_prefix_suffix(path: Path, suffix: str | None) -> tuple[str, str]:
    suffix = path.suffix if suffix is None else suffix
    if len(os.fsencode(suffix)) > _MAX_SUFFIX:
        suffix = ""
    room = name_max(path.parent) - len(os.fsencode(suffix)) - _RANDOM - len(TEMP_MARK) - 1
    name = os.fsencode(path.name)[: max(room, 1)].decode(errors="ignore") or "_"
    return f".{name}{TEMP_MARK}", suffix


def temp_target(name: str) -> str | None:
    """The target's name (as far as it fits) if ``name`` is one of :func:`temp_file`'s
    temporary names, else None."""
    import re

    m = re.fullmatch(r"\.(.+)" + re.escape(TEMP_MARK) + rf"[a-z0-9_]{{{_RANDOM}}}(\.[^.]+)?", name)
    return m.group(1) if m else None


def temp_file(path, suffix: str | None = None) -> str:
    """Create a new empty temporary file beside ``path`` (in its folder, which must exist)
    and return its path: ``.NAME.part.XXXXXXXX`` + ``suffix`` (default: the target's
    extension), NAME shortened so that the name fits the file system's limit."""
    path = Path(path)
    prefix, suffix = _temp_prefix_suffix(path, suffix)
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=path.parent)
    os.close(fd)
    return tmp


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def publish(tmp, path) -> Path:
    """Rename the finished temporary file ``tmp`` to ``path`` with the permissions a
    plain ``open()`` would give (mkstemp creates 0600 files)."""
    os.chmod(tmp, 0o666 & ~_umask())
    os.replace(tmp, path)
    return Path(path)


def atomic_write(
    path,
    write: Callable[[IO], None],
    binary: bool = False,
    check: Callable[[str], None] | None = None,
) -> Path:
    """Call ``write(f)`` on a temporary file beside ``path``, optionally ``check(tmp)``
    the written file, then rename it to ``path``.  On any error the temporary file is
    removed and ``path`` is untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_file(path)
    try:
        with open(tmp, "wb" if binary else "w", **({} if binary else {"newline": ""})) as f:
            write(f)
        if check is not None:
            check(tmp)
        publish(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def json_safe(x):
    """``x`` with numpy scalars and arrays as Python numbers and lists, complex numbers as
    ``[real, imag]`` and non-finite floats as None, so that strict JSON can hold it."""
    import numpy as np

    if isinstance(x, dict):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, np.ndarray):
        return json_safe(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        return v if math.isfinite(v) else None
    if isinstance(x, complex):
        return [json_safe(x.real), json_safe(x.imag)]
    return x


def write_json(path, doc, indent: int | None = 2) -> Path:
    """Write ``doc`` (through :func:`json_safe`) as strict JSON to ``path``, atomically."""
    return atomic_write(
        path, lambda f: json.dump(json_safe(doc), f, indent=indent, allow_nan=False)
    )


class FolderBusy(ValueError):
    """Another process holds the folder's lock (a ValueError: the command line's exit 2)."""


class FolderLock:
    """An exclusive OS lock on ``folder`` for one process, as a context manager.

    The lock is ``flock`` on the file ``folder/.evvt.lock``, which holds the owner's
    process id.  The operating system releases it when the process ends, however it ends
    (``kill -9`` included), so a stale lock never blocks.  A second process (or a second
    lock in this process) is refused at once with :class:`FolderBusy` naming the lock file,
    the owner's process id and ``what`` it is doing.

    The lock file stays in the folder after the lock is released (removing it would let
    two processes hold locks on two different files); if the lock created the folder or
    the file and ``release(remove=True)`` is asked (nothing was written), both go again.

    Parameters
    ----------
    folder : path
        Created (with its parents) if missing.
    what : str
        What the holder does there, for the refusal (``"a sweep"``).
    flag : str
        The option that named the folder, for the refusal (``"--out"``).
    """

    NAME = ".evvt.lock"

    def __init__(self, folder, what: str = "a run", flag: str = "--out"):
        self.folder, self.what, self.flag = Path(folder), what, flag
        self.path = self.folder / self.NAME
        self._fd: int | None = None
        #: The folders :meth:`acquire` created, topmost first.
        self.created: list[Path] = []
        self._new_file = False

    def acquire(self) -> FolderLock:
        import fcntl

        p = self.folder
        while not p.exists() and p != p.parent:
            self.created.insert(0, p)
            p = p.parent
        self.folder.mkdir(parents=True, exist_ok=True)
        while True:
            existed = self.path.exists()
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o666 & ~_umask())
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as e:
                os.close(fd)
                if e.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise
                raise FolderBusy(
                    f"{self.flag} {self.folder}: {self.what} (process "
                    f"{self._owner()}) is running in this folder (it holds the "
                    f"lock {self.path}); wait for it to end, or choose another "
                    f"{self.flag}"
                ) from None
            try:  # the file we locked is still the lock file
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd, self._new_file = fd, not existed
        return self

    def _owner(self) -> str:
        try:
            text = self.path.read_text().strip()
        except OSError:
            return "id unknown"
        return f"id {text}" if text.isdigit() else "id unknown"

    def release(self, remove: bool = False) -> None:
        """Release the lock; ``remove``: also remove the lock file and the folders the lock
        created if this lock created them and they hold nothing else."""
        if self._fd is None:
            return
        if remove and self._new_file:
            try:
                self.path.unlink()  # still locked: nobody can have taken it
            except OSError:
                pass
        os.close(self._fd)
        self._fd = None
        if remove and self._new_file:
            for folder in reversed(self.created):
                try:
                    folder.rmdir()
                except OSError:
                    break

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
