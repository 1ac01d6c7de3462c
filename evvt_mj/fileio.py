# evvt_mj.fileio: atomic file writing (temporary name, then rename) and strict JSON.
"""Write files so that a reader never sees half a file: write to a temporary file in
the target folder, then rename it over the target."""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Callable, IO

__all__ = ["atomic_write", "publish", "json_safe", "write_json"]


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
    return atomic_write(path, lambda f: json.dump(json_safe(doc), f, indent=indent,
                                                  allow_nan=False))
