# evvt_mj.sim.threads: the thread rule of a simulator (one thread at a time).
"""One :class:`~evvt_mj.sim.simulator.Simulator` is driven by one thread at a time.

MuJoCo's ``mj_step`` releases the GIL, so two threads stepping (or resetting) the same
``mjData`` at once corrupt it: MuJoCo warnings (singular inertia, NaN accelerations),
"nefc under-allocation" or a segmentation fault.  :class:`OneThread` refuses the second
thread instead of waiting for the first: it is a lock taken without blocking, re-entrant
for the thread that holds it (``run`` calls ``step``), held once per call of the
guarded methods (a control period or a whole run), never per physics step.
"""

from __future__ import annotations

import functools
import threading

__all__ = ["ConcurrentUseError", "OneThread", "exclusive"]


class ConcurrentUseError(RuntimeError):
    """A simulator was called from a second thread while another thread used it."""


class OneThread:
    """A context manager that lets one thread in at a time and refuses the others.

    Parameters
    ----------
    what : str
        The object guarded, named in the error (e.g. ``"Simulator"``).
    """

    __slots__ = ("_lock", "_what", "_holder", "_ident", "_depth")

    def __init__(self, what: str):
        self._lock = threading.RLock()
        self._what = what
        self._holder = ""
        self._ident = None  # the holding thread's identifier while _depth > 0
        self._depth = 0

    def held(self) -> bool:
        """True if the calling thread is inside this context (it holds the lock): a call
        made there is let in without taking it again."""
        return self._depth > 0 and self._ident == threading.get_ident()

    def __enter__(self):
        if not self._lock.acquire(blocking=False):
            raise ConcurrentUseError(
                f"{self._what} is in use by thread {self._holder!r}: one {self._what} is "
                "driven by one thread at a time (reset, step, advance, run, forward, "
                f"installed, set_engine_speed); give each thread its own {self._what} (they "
                "run in parallel), or serialise the calls with a lock of your own"
            )
        if self._depth == 0:
            self._holder = threading.current_thread().name
            self._ident = threading.get_ident()
        self._depth += 1
        return self

    def __exit__(self, *exc):
        self._depth -= 1
        self._lock.release()
        return False


def exclusive(method):
    """Decorator: ``method`` runs holding its object's ``_one_thread`` (:class:`OneThread`)."""

    @functools.wraps(method)
    def call(self, *args, **kwargs):
        with self._one_thread:
            return method(self, *args, **kwargs)

    return call
