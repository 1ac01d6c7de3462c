"""Progress bar: drawn on a terminal only, silent otherwise; LogBar keeps plain lines."""
import io
import time

from evvt_mj.progress import Bar, LogBar, interactive


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_interactive_needs_a_terminal_and_not_quiet():
    assert interactive(Tty()) and not interactive(Tty(), quiet=True)
    assert not interactive(io.StringIO())


def test_bar_silent_when_not_a_tty():
    s = io.StringIO()
    with Bar("work", total=5, stream=s) as bar:
        for k in range(5):
            bar(k + 1, 5)
        bar.write("a line")               # still printed, to stdout
    assert s.getvalue() == ""
    assert not bar.enabled


def test_bar_silent_when_quiet_on_a_tty():
    s = Tty()
    with Bar("work", total=3, stream=s, quiet=True) as bar:
        bar(3, 3)
    assert s.getvalue() == ""


def test_bar_draws_with_carriage_returns_on_a_tty():
    s = Tty()
    with Bar("frames", total=4, stream=s, min_interval_s=0.0) as bar:
        for k in range(4):
            bar(k + 1, 4)
    out = s.getvalue()
    assert out.startswith("\r") and out.endswith("\n") and out.count("\n") == 1
    assert "frames [" in out and "4/4 100 %" in out
    bar.close()                                   # idempotent: no second line end
    assert s.getvalue() == out


def test_spinner_ticks_during_one_long_call():
    """The spinner redraws on its own while the caller is busy: wait (up to 10 s, so a
    loaded machine cannot fail it) until it has drawn three times."""
    s = Tty()
    with Bar("identify", stream=s, spin_s=0.01):
        deadline = time.monotonic() + 10.0
        while s.getvalue().count("\r") < 3 and time.monotonic() < deadline:
            time.sleep(0.01)
    assert s.getvalue().count("\r") >= 3 and "identify " in s.getvalue()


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
    assert out == "bench: 2 runs\n"               # the counted lines became the bar
    assert "2/2 100 %" in s.getvalue() and "step b" in s.getvalue()


def test_logbar_quiet_prints_nothing(capsys):
    s = Tty()
    with LogBar("x", quiet=True, stream=s) as log:
        log("a")
        log("[1/1] b")
    assert capsys.readouterr().out == "" and s.getvalue() == ""
