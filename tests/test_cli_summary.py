"""`evvt simulate`: default run lengths that fit the reference, a summary line per kind of
reference (from evvt_mj.sim.metrics, computed there only), a too-short run said so, and
the plot's time axis named after the reference."""

import numpy as np
import pytest

from evvt_mj.cli import main
from evvt_mj.sim.references import CYCLE_DEG, Sine, Square, Step, transition
from evvt_mj.sim.runs import default_duration_s, setup_run

ANALYTIC = ["--plant", "analytic", "--no-cam-load"]


@pytest.mark.parametrize("rpm", [800.0, 1500.0, 6000.0])
def test_default_length_of_a_transition_is_the_closed_loops_own(rpm):
    """4 engine cycles after the 1-cycle hold: the same float as run_closed_loop's
    default, so the default transition run is unchanged."""
    ref = transition()
    assert default_duration_s(ref, rpm) == float(ref.cycle_ends(4)[-1] / (6 * rpm))
    assert default_duration_s(ref, 1500.0) == pytest.approx(0.4)


@pytest.mark.parametrize("freq, periods", [(1.0, 2), (0.2, 2), (10.0, 4), (2.0, 2)])
def test_default_length_of_a_sine_is_whole_periods_at_least_2(freq, periods):
    t0 = 720.0 / 9000.0  # 1 cycle at 1500 rpm
    d = default_duration_s(Sine(frequency_hz=freq, period_cycles=None), 1500.0)
    n = (d - t0) * freq
    assert n == pytest.approx(round(n), abs=1e-9) and round(n) == periods
    assert d - t0 >= 4 * 0.08 - 1e-12  # at least the 4 cycles of a transition


def test_default_length_of_a_square_wave_shows_several_edges():
    ref = Square()  # 25 engine cycles a period
    d = default_duration_s(ref, 1500.0)
    period = 25 * CYCLE_DEG / 9000.0
    assert d == pytest.approx(0.08 + 2 * period)
    t = np.linspace(0.0, d, 20001)[:-1]
    edges = np.count_nonzero(np.diff(ref.at_time(t, 1500.0)) != 0)
    assert edges == 4  # was 1 in the 0.4 s default


def test_default_length_of_a_step_covers_rise_and_settling():
    assert default_duration_s(Step(), 1500.0) == pytest.approx(0.08 + 1.5)
    assert default_duration_s(Step(), 600.0) == pytest.approx(0.2 + 1.5)
    assert setup_run({"reference": "step"}).duration == default_duration_s(Step(), 1500.0)
    assert setup_run({"reference": "step", "duration": 0.3}).duration == 0.3


def _summary(capsys, *args):
    assert main(["simulate", *ANALYTIC, *args]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-1].startswith("health:")
    return out[:-1]


def test_summary_of_a_transition_lists_cycle_ends_and_their_rms(capsys):
    (line,) = _summary(capsys)
    assert line.startswith("cycle-end errors [crank deg, phase - reference]: ")
    assert line.count(",") >= 3 and "RMS" in line and "worst" in line


def test_summary_of_a_sine_is_its_amplitude_ratio_lag_and_rms(capsys):
    from evvt_mj.sim.closedloop import run_closed_loop
    from evvt_mj.sim.metrics import run_metrics

    (line,) = _summary(capsys, "--reference", "sine", "--frequency", "2")
    assert "cycle-end" not in line
    s = setup_run({"reference": "sine", "frequency": 2.0, "plant": "analytic", "no_cam_load": True})
    m = run_metrics(
        run_closed_loop(
            s.controller, s.reference, s.params, rpm=s.rpm, plant="analytic", duration_s=s.duration
        ),
        s.reference,
    )
    assert f"amplitude ratio {m['amplitude_ratio']:.3g}" in line
    assert f"lag {m['lag_deg']:.3g} deg" in line and f"({m['lag_s']:.3g} s)" in line
    assert f"tracking error RMS {m['tracking_error_rms_deg']:.3g} crank deg" in line
    assert "periods 2-2 of 2" in line


def test_summary_of_a_step_is_rise_overshoot_settling(capsys):
    (line,) = _summary(capsys, "--reference", "step", "--controller", "pd")
    assert line.startswith("step 10 -> 30 crank deg at 0.08 s")
    for word in ("10-90 % rise", "overshoot", "2 % settling", "final error"):
        assert word in line
    assert "n/a" not in line


def test_summary_of_a_square_wave_counts_its_edges(capsys):
    (line,) = _summary(capsys, "--reference", "square", "--controller", "pd")
    assert line.startswith("square wave 0.5 Hz, 4 edges in the run: tracking error RMS")
    # the run ends on an edge: the error shown is where the last plateau ends, not the jump
    import re

    err = float(
        re.search(r"end of the last plateau \(t = [0-9.]+ s\) ([-+0-9.e]+) crank deg", line).group(
            1
        )
    )
    assert abs(err) < 2.0, line


@pytest.mark.parametrize(
    "args, needle",
    [
        (
            ["--duration", "0.1"],
            "no cycle-end errors: the run (0.1 s) ends before the first engine "
            "cycle after the reference's start ends (0.16 s at 1500 rpm); give "
            "--duration 0.16 or more",
        ),
        (["--duration", "0.05"], "the run (0.05 s) ends before the reference starts (0.08 s"),
        (["--reference", "sine", "--duration", "1.5"], "sine 1 Hz: no amplitude ratio or lag"),
        (
            ["--reference", "step", "--duration", "0.09"],
            "no 10-90 % rise by the end of the run (0.09 s)",
        ),
    ],
)
def test_a_run_too_short_for_its_summary_says_so(args, needle, capsys):
    (line,) = _summary(capsys, *args)
    assert needle in line, line
    if "sine" in args:
        assert "give --duration 2.08 or more" in line and "has 1" in line


@pytest.mark.parametrize(
    "ref, kind",
    [
        ("Ramps", "transition"),
        ("Step", "step"),
        ("Sine", "sinusoid"),
        ("Square", "square wave"),
        ("Samples", "sequence"),
    ],
)
def test_plot_time_axis_names_the_reference(ref, kind, tmp_path, monkeypatch):
    from evvt_mj.render import figures as F

    labels = []

    def save(fig, path):
        labels.append(fig.axes[-1].get_xlabel())
        import matplotlib.pyplot as plt

        plt.close(fig)
        return path

    monkeypatch.setattr(F, "save", save)

    class Run:
        def __init__(self):
            t = np.linspace(0, 0.4, 81)
            self.trajectory = type(
                "T",
                (),
                dict(
                    t_s=t,
                    reference_deg=0 * t,
                    phase_deg=0 * t,
                    measured_deg=0 * t,
                    command_deg_s=0 * t,
                    ring_speed_rad_s=0 * t,
                ),
            )()
            self.meta = {"reference": {"type": ref, "start_cycle": 1.0}, "rpm": 1500.0}
            self.cycle_ends = np.zeros((0, 4))

    F.phase_tracking({"pd": Run()}, "t", tmp_path / "p.png")
    assert labels == [f"time from the start of the {kind} [ms]"]
