# evvt_mj.progress: the command line's progress bars, drawn by tqdm.
"""Progress on stderr for long commands, drawn only for a person watching.

:class:`Bar` is a :class:`tqdm.tqdm` bar (``label  40%|####    | 12/30 [00:07], note``) when the total is known, or the label with the elapsed time when it is not (a
background thread refreshes it through one long call).  It draws only when its stream
is a terminal and the command is not ``--quiet``; otherwise tqdm is disabled and every
method is a no-op, so logs and pipes see nothing of it.  :class:`LogBar` adapts the
``log(line)`` callables of the studies (:func:`evvt_mj.studies.simstudy.reproduce`,
:func:`evvt_mj.studies.benchreport.reproduce`): on a terminal, lines carrying ``[i/n]``
move the bar and the others are printed above it; elsewhere every line is printed as is.
"""

from __future__ import annotations

import os
import re
import sys
import threading

from tqdm import tqdm

__all__ = ["interactive", "Bar", "LogBar"]

#: Held while a bar draws from its refresh thread, and across fork() (the studies'
#: process pools), so that a child never inherits the stream's lock mid-write.
_LOCK = threading.Lock()
if hasattr(os, "register_at_fork"):
    os.register_at_fork(
        before=_LOCK.acquire, after_in_parent=_LOCK.release, after_in_child=_LOCK.release
    )

#: The elapsed time only: a caller that knows better gives its own ETA in the note (the
#: sweep's, which counts only the runs of this session, not the resumed ones).
_COUNTED = "{desc} {percentage:3.0f}%|{bar:24}| {n_fmt}/{total_fmt} [{elapsed}]{postfix}"
_SPINNER = "{desc} [{elapsed}]{postfix}"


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


def _size(stream) -> dict:
    """tqdm's size options: none if the terminal reports its size (tqdm follows it),
    else 80 x 24: on a terminal of unknown size (0 x 0, as under `script`) tqdm would
    draw nothing."""
    try:
        size = os.get_terminal_size(stream.fileno())
        if size.columns > 0 and size.lines > 0:
            return {"dynamic_ncols": True}
    except (AttributeError, ValueError, OSError):
        pass
    return {"ncols": 80, "nrows": 24}


class Bar:
    """A status line on ``stream``: a tqdm bar, or the elapsed time without a total.

    Parameters
    ----------
    label : str
        Text at the start of the line.
    total : int, optional
        Number of steps; None shows the elapsed time instead of a bar until
        :meth:`update` gives one.
    stream : file, optional
        Default ``sys.stderr``.
    enabled : bool, optional
        Default :func:`interactive` (``stream`` is a terminal and not ``quiet``).
    quiet : bool
        Never draw.
    spin_s : float, optional
        Refresh every ``spin_s`` [s] from a background thread (the elapsed time of a
        single long call); default 0.2 s without a total, none with one.
    min_interval_s : float
        Least time between two redraws by :meth:`update` [s] (tqdm's ``mininterval``).

    Examples
    --------
    >>> with Bar("frames", total=3, enabled=False) as bar:
    ...     for k in range(3):
    ...         bar(k + 1, 3)
    """

    def __init__(
        self,
        label: str,
        total: int | None = None,
        *,
        stream=None,
        enabled: bool | None = None,
        quiet: bool = False,
        spin_s: float | None = None,
        min_interval_s: float = 0.1,
    ):
        self.stream = sys.stderr if stream is None else stream
        self.enabled = (
            interactive(self.stream, quiet) if enabled is None else bool(enabled and not quiet)
        )
        self._closed = False
        self._t = tqdm(
            total=total,
            desc=label,
            file=self.stream,
            disable=not self.enabled,
            mininterval=float(min_interval_s),
            leave=True,
            bar_format=_COUNTED if total else _SPINNER,
            **(_size(self.stream) if self.enabled else {}),
        )
        self._stop = threading.Event()
        self._thread = None
        if spin_s is None and total is None:
            spin_s = 0.2
        if self.enabled and spin_s:
            self._thread = threading.Thread(target=self._tick, args=(float(spin_s),), daemon=True)
            self._thread.start()

    @property
    def done(self) -> int:
        return int(self._t.n)

    @property
    def total(self) -> int | None:
        return self._t.total

    def update(
        self, done: int | None = None, total: int | None = None, note: str | None = None
    ) -> None:
        """Set the count (and total, note) and redraw (at most every ``min_interval_s``;
        the last step always)."""
        if not self.enabled or self._closed:
            return
        t = self._t
        if total is not None and total != t.total:
            t.total = int(total)
            t.bar_format = _COUNTED if total else _SPINNER
        if note is not None:
            t.set_postfix_str(note, refresh=False)
        if done is None:
            t.refresh()
            return
        step = int(done) - t.n
        if step:
            t.update(step)
        if t.total is not None and t.n >= t.total or not step:
            t.refresh()

    def __call__(self, done: int, total: int | None = None) -> None:
        """``progress(done, total)``, the callback form (e.g. for animation frames)."""
        self.update(done, total)

    def reset(self, note: str = "") -> None:
        """Back to the elapsed time without a total (a new phase of the work)."""
        if self.enabled and not self._closed:
            self._t.reset(total=None)
            self._t.bar_format = _SPINNER
            self._t.set_postfix_str(note, refresh=False)

    def write(self, text: str, file=None) -> None:
        """Print ``text`` as a line of its own (to ``file``, default stdout), above the bar."""
        out = sys.stdout if file is None else file
        if self.enabled and not self._closed:
            with _LOCK:
                self._t.clear()
                print(text, file=out, flush=True)
                self._t.refresh()
        else:
            print(text, file=out, flush=True)

    def close(self) -> None:
        """Stop the refresh thread, draw the final state and end the line (once; later
        calls and updates do nothing)."""
        if self._closed:
            return
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        self._t.close()
        self._closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _tick(self, every: float) -> None:
        while not self._stop.wait(every):
            with _LOCK:
                try:
                    self._t.refresh()
                except (ValueError, OSError):  # closed stream: stop drawing
                    return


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
    line as its note; any other line is printed above the bar, which then shows the
    elapsed time until the next count.
    """

    _COUNT = re.compile(r"\[(\d+)/(\d+)\]\s*")

    def __init__(self, label: str, quiet: bool = False, stream=None, enabled: bool | None = None):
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
            self.bar.update(int(m.group(1)), int(m.group(2)), note=line[m.end() :].strip())
        else:
            self.bar.reset()
            self.bar.write(line)

    def close(self) -> None:
        self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
