# evvt_mj._gl: pick MuJoCo's OpenGL backend before mujoco is imported.
"""Offscreen OpenGL for headless machines.

MuJoCo reads ``MUJOCO_GL`` when ``mujoco`` is first imported.  :func:`select` runs when
``evvt_mj`` is imported (before any of its modules imports mujoco) and, if the user has
not chosen a backend and there is no display, sets it to ``egl`` (Mesa's software EGL
works without a GPU) or, failing that, ``osmesa``.  Nothing is loaded here: the choice
is made from the shared libraries the system can find.  :func:`require` is called by
the renderer and raises a clear error naming the missing system packages.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

__all__ = ["select", "require", "advice", "no_rendering", "CHOSEN", "LATE"]

#: The backend this module chose ("egl", "osmesa"), or None (user's choice or a display).
CHOSEN: str | None = None
#: mujoco was already imported when :func:`select` ran (then MUJOCO_GL came too late).
LATE = False

_PACKAGES = {
    "egl": "libegl1 libegl-mesa0 libgl1-mesa-dri (Debian/Ubuntu) or mesa-libEGL (Fedora)",
    "osmesa": "libosmesa6 (Debian/Ubuntu) or mesa-libOSMesa (Fedora)",
}


def _has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def select() -> str | None:
    """Set ``MUJOCO_GL`` for a headless machine unless already set; returns the choice."""
    global CHOSEN, LATE
    if "MUJOCO_GL" in os.environ or _has_display() or sys.platform == "darwin":
        return None
    LATE = "mujoco" in sys.modules
    for backend, lib in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(lib):
            os.environ["MUJOCO_GL"] = backend
            if backend == "osmesa":
                os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
            CHOSEN = backend
            return backend
    return None


def no_rendering() -> bool:
    """Declare that this process will not render (a command that only simulates): set
    ``MUJOCO_GL=disable`` so that ``import mujoco`` skips loading an OpenGL backend
    (EGL and PyOpenGL: about a tenth of a second), unless the user chose a backend or
    mujoco is already imported.  Child processes inherit it.  Returns True if set."""
    global CHOSEN
    if "mujoco" in sys.modules or ("MUJOCO_GL" in os.environ and CHOSEN is None):
        return False
    os.environ["MUJOCO_GL"] = "disable"
    CHOSEN = None
    return True


def require() -> str:
    """The backend in use, or RuntimeError naming what to install."""
    gl = os.environ.get("MUJOCO_GL")
    if gl:
        return gl
    if _has_display():
        return "glfw"
    raise RuntimeError(
        "no OpenGL backend for offscreen rendering: no display, and neither libEGL nor "
        f"libOSMesa was found. Install {_PACKAGES['egl']}, or {_PACKAGES['osmesa']}; "
        "or set MUJOCO_GL yourself"
    )


def advice() -> str:
    """What to do when a GL context cannot be made (for error messages)."""
    if LATE:
        return (
            "mujoco was imported before evvt_mj, so MUJOCO_GL was set too late: "
            "import evvt_mj first, or run with MUJOCO_GL=egl in the environment"
        )
    return f"install {_PACKAGES['egl']}, or {_PACKAGES['osmesa']} with MUJOCO_GL=osmesa"
