"""Progress bars (tqdm): drawn on a terminal only, silent otherwise and when quiet;
LogBar keeps plain lines off a terminal.  No test waits on the clock: the refresh
thread is checked by the redraws it makes, waited for on an event."""

import io
import threading

from evvt_mj.progress import Bar, LogBar, interactive


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_interactive_needs_a_terminal_and_not_quiet():
    assert interactive(Tty()) and not interactive(Tty(), quiet=True)
    assert not interactive(io.StringIO())


def test_bar_silent_when_not_a_tty(capsys):
    s = io.StringIO()
    with Bar("work", total=5, stream=s) as bar:
        for k in range(5):
            bar(k + 1, 5)
        bar.write("a line")  # still printed, to stdout
    assert s.getvalue() == "" and not bar.enabled
    assert capsys.readouterr().out == "a line\n"


def test_bar_silent_when_quiet_on_a_tty():
    s = Tty()
    with Bar("work", total=3, stream=s, quiet=True) as bar:
        bar(3, 3)
    assert s.getvalue() == ""


def test_bar_draws_count_and_note_on_a_tty_and_closes_once():
    s = Tty()
    with Bar("frames", total=4, stream=s, min_interval_s=0.0) as bar:
        for k in range(4):
            bar.update(k + 1, 4, note=f"failures 0, ETA 0:0{3 - k}")
    out = s.getvalue()
    assert "frames" in out and "4/4" in out and "100%" in out and "failures 0, ETA 0:00" in out
    assert out.endswith("\n") and out.count("\n") == 1
    assert bar.done == 4 and bar.total == 4
    bar.close()  # idempotent: no second line end
    assert s.getvalue() == out


def test_bar_total_given_late_turns_the_elapsed_time_into_a_bar():
    s = Tty()
    with Bar("sweep", stream=s, spin_s=0, min_interval_s=0.0) as bar:
        bar.update(2, 8, note="failures 1")
    assert "2/8" in s.getvalue() and "failures 1" in s.getvalue()


def test_refresh_thread_redraws_during_one_long_call(monkeypatch):
    """The elapsed time is redrawn by the background thread while the caller is busy:
    three redraws are waited for on an event (no clock in the assert)."""
    s = Tty()
    seen = threading.Event()
    calls = []
    bar = Bar("identify", stream=s, spin_s=0.001)
    real = bar._t.refresh

    def refresh(*a, **k):
        calls.append(threading.current_thread() is not threading.main_thread())
        if sum(calls) >= 3:
            seen.set()
        return real(*a, **k)

    bar._t.refresh = refresh
    assert seen.wait(60.0)
    bar.close()
    assert sum(calls) >= 3 and "identify" in s.getvalue()


def test_logbar_lines_without_a_tty(capsys):
    log = LogBar("bench", stream=io.StringIO())
    log("bench: 3 runs")
    log("  [1/3] step grade=5W-20: 1.0 s")
    log.close()
    assert capsys.readouterr().out == "bench: 3 runs\n  [1/3] step grade=5W-20: 1.0 s\n"


def test_logbar_counts_move_the_bar_on_a_tty(capsys):
    s = Tty()
    with LogBar("bench", stream=s) as log:
        log("bench: 2 runs")
        log("  [1/2] step a: 1.0 s")
        log("  [2/2] step b: 1.0 s")
    out = capsys.readouterr().out
    assert out == "bench: 2 runs\n"  # the counted lines became the bar
    assert "2/2" in s.getvalue() and "100%" in s.getvalue() and "step b" in s.getvalue()


def test_logbar_quiet_prints_nothing(capsys):
    s = Tty()
    with LogBar("x", quiet=True, stream=s) as log:
        log("a")
        log("[1/1] b")
    assert capsys.readouterr().out == "" and s.getvalue() == ""
