# evvt_mj.progress: a dependency-free progress bar for the command line.
"""Progress on stderr for long commands, drawn only for a person watching.

:class:`Bar` redraws one line with carriage returns: ``label [#####.....] 12/40 30 %
0:07 note`` when the total is known, or a spinner with the elapsed time when it is not
(a background thread keeps it turning through one long call).  It draws only when its
stream is a terminal and the command is not ``--quiet``; otherwise every method is a
no-op, so logs and pipes see nothing of it.  :class:`LogBar` adapts the ``log(line)``
callables of the studies (:func:`evvt_mj.studies.simstudy.reproduce`,
:func:`evvt_mj.studies.benchreport.reproduce`): on a terminal, lines carrying ``[i/n]`` move
the bar and the others are printed above it; elsewhere every line is printed as is.
"""
from __future__ import annotations

import os
import re
import shutil
import sys
import threading
import time

__all__ = ["interactive", "Bar", "LogBar"]

_SPIN = "|/-\\"

#: Every bar draws under this lock.  It is also held across fork() (the studies' process
#: pools), so a child never inherits a stream lock taken by a spinner thread mid-write.
_LOCK = threading.Lock()
if hasattr(os, "register_at_fork"):
    os.register_at_fork(before=_LOCK.acquire, after_in_parent=_LOCK.release,
                        after_in_child=_LOCK.release)


def interactive(stream=None, quiet: bool = False) -> bool:
    """True if progress should be drawn on ``stream`` (default stderr): not ``quiet``
    and the stream is a terminal."""
    if quiet:
        return False
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def _clock(s: float) -> str:
    m, s = divmod(int(s), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Bar:
    """One redrawn status line on ``stream``.

    Parameters
    ----------
    label : str
        Text at the start of the line.
    total : int, optional
        Number of steps; None draws a spinner with the elapsed time instead of a bar.
    stream : file, optional
        Default ``sys.stderr``.
    enabled : bool, optional
        Default :func:`interactive` (``stream`` is a terminal and not ``quiet``).
    quiet : bool
        Never draw.
    spin_s : float, optional
        Redraw every ``spin_s`` [s] from a background thread (the spinner of a single
        long call); default 0.2 s for a spinner, none for a bar.
    min_interval_s : float
        Least time between two redraws by :meth:`update` [s] (the last step always
        draws).

    Examples
    --------
    >>> with Bar("frames", total=3, enabled=False) as bar:
    ...     for k in range(3):
    ...         bar(k + 1, 3)
    """

    def __init__(self, label: str, total: int | None = None, *, stream=None,
                 enabled: bool | None = None, quiet: bool = False, spin_s: float | None = None,
                 min_interval_s: float = 0.1, width: int = 24):
        self.label = label
        self.total = total
        self.done = 0
        self.note = ""
        self.stream = sys.stderr if stream is None else stream
        self.enabled = interactive(self.stream, quiet) if enabled is None else bool(enabled and not quiet)
        self.width = int(width)
        self.min_interval_s = float(min_interval_s)
        self.t0 = time.monotonic()
        self._last = -1.0
        self._spin = 0
        self._shown = False
        self._closed = False
        self._lock = _LOCK
        self._stop = threading.Event()
        self._thread = None
        if spin_s is None and total is None:
            spin_s = 0.2
        if self.enabled and spin_s:
            self._thread = threading.Thread(target=self._tick, args=(float(spin_s),), daemon=True)
            self._thread.start()

    # -- public ------------------------------------------------------------------
    def update(self, done: int | None = None, total: int | None = None,
               note: str | None = None) -> None:
        """Set the count (and total, note) and redraw (at most every ``min_interval_s``)."""
        if done is not None:
            self.done = int(done)
        if total is not None:
            self.total = int(total)
        if note is not None:
            self.note = note
        last = self.total is not None and self.done >= self.total
        self._draw(force=last)

    def __call__(self, done: int, total: int | None = None) -> None:
        """``progress(done, total)``, the callback form (e.g. for animation frames)."""
        self.update(done, total)

    def write(self, text: str, file=None) -> None:
        """Print ``text`` as a line of its own (to ``file``, default stdout), above the bar."""
        with self._lock:
            if self._shown:
                self._raw("\r\033[K")
                self._shown = False
            print(text, file=sys.stdout if file is None else file, flush=True)
        self._draw(force=True)

    def close(self) -> None:
        """Stop the spinner, draw the final state and end the line (once; later calls
        and updates do nothing)."""
        if self._closed:
            return
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if self.enabled:
            self._draw(force=True)
            with self._lock:
                if self._shown:
                    self._raw("\n")
                    self._shown = False
        self._closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    # -- drawing -------------------------------------------------------------------
    def render(self) -> str:
        """The status line (without carriage return), fitted to the terminal width."""
        el = _clock(time.monotonic() - self.t0)
        if self.total:
            frac = min(1.0, max(0.0, self.done / self.total))
            n = int(round(frac * self.width))
            line = (f"{self.label} [{'#' * n}{'.' * (self.width - n)}] {self.done}/{self.total} "
                    f"{100 * frac:3.0f} % {el}")
        else:
            line = f"{self.label} {_SPIN[self._spin % len(_SPIN)]} {el}"
        if self.note:
            line += f"  {self.note}"
        cols = shutil.get_terminal_size((80, 24)).columns - 1
        return line[:max(10, cols)]

    def _raw(self, s: str) -> None:
        try:
            self.stream.write(s)
            self.stream.flush()
        except (ValueError, OSError):           # closed stream: stop drawing
            self.enabled = False

    def _draw(self, force: bool = False) -> None:
        if not self.enabled or self._closed:
            return
        now = time.monotonic()
        with self._lock:
            if not force and now - self._last < self.min_interval_s:
                return
            self._last = now
            self._raw("\r" + self.render() + "\033[K")
            self._shown = True

    def _tick(self, every: float) -> None:
        while not self._stop.wait(every):
            self._spin += 1
            self._draw(force=True)


class LogBar:
    """A ``log(line)`` callable: progress lines on a terminal, plain lines elsewhere.

    Parameters
    ----------
    label : str
        The bar's label.
    quiet : bool
        Print and draw nothing.
    stream : file, optional
        Where the bar goes (default stderr); lines go to stdout.
    enabled : bool, optional
        Draw the bar (default: ``stream`` is a terminal); when False every line is
        printed as it comes (the studies' own progress lines).

    Notes
    -----
    A line containing ``[i/n]`` (the per-run lines of
    :func:`evvt_mj.studies.benchstudy.run_tasks`) sets the bar to i of n with the rest of the
    line as its note; any other line is printed above the bar, which then shows a
    spinner with the elapsed time until the next count.
    """

    _COUNT = re.compile(r"\[(\d+)/(\d+)\]\s*")

    def __init__(self, label: str, quiet: bool = False, stream=None,
                 enabled: bool | None = None):
        self.quiet = bool(quiet)
        self.bar = Bar(label, None, stream=stream, enabled=enabled, quiet=quiet, spin_s=0.5)

    def __call__(self, line: str) -> None:
        if self.quiet:
            return
        if not self.bar.enabled:
            print(line, flush=True)
            return
        m = self._COUNT.search(line)
        if m:
            self.bar.update(int(m.group(1)), int(m.group(2)), note=line[m.end():].strip())
        else:
            self.bar.total, self.bar.done = None, 0
            self.bar.note = ""
            self.bar.write(line)

    def close(self) -> None:
        self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
