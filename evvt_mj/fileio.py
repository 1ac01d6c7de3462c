# evvt_mj.fileio: atomic file writing (temporary name, then rename).
"""Write files so that a reader never sees half a file: write to a temporary file in
the target folder, then rename it over the target."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable, IO

__all__ = ["atomic_write", "publish"]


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


def atomic_write(path, write: Callable[[IO], None], binary: bool = False,
                 check: Callable[[str], None] | None = None) -> Path:
    """Call ``write(f)`` on a temporary file beside ``path``, optionally ``check(tmp)``
    the written file, then rename it to ``path``.  On any error the temporary file is
    removed and ``path`` is untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"newline": ""})) as f:
            write(f)
        if check is not None:
            check(tmp)
        publish(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
