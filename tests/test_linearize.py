"""The MuJoCo model's own linearisation u [deg/s] -> phase [crank deg] (evvt_mj.ident.linearize)
against eq. (40) discretised with the same zero-order hold, and `evvt linearize`."""

import json

import numpy as np
import pytest

from evvt_mj import bench, paper
from evvt_mj.cli import main
from evvt_mj.ident import BAR_DB, BAR_DEG, compare_with_plant, linearize

#: Integrator gain lim (z-1) H(z)/T [crank deg/s per deg/s]: (40)'s velocity gain 2 k = 6,
#: within this relative tolerance (measured: paper 4e-6, bench 8e-5).
GAIN_RTOL = 1e-3


@pytest.fixture(scope="module")
def paper_lin():
    return linearize(paper(), rpm=1500.0)


def test_linearisation_matches_eq40_paper_preset(paper_lin):
    """Eq. (40) (analytic.plant, c2d zoh 5 ms) vs the MuJoCo model's linearisation, paper
    preset, 0.1-300 rad/s: within 0.5 dB and 3 deg, the bar (measured 1.35e-4 dB,
    1.7e-3 deg; before the leapfrog-consistent governor 0.037 dB, 0.36 deg), and within
    10x the measured values, so a drift of the scheme shows."""
    c = compare_with_plant(paper_lin)
    assert c.bar_db == BAR_DB == 0.5 and c.bar_deg == BAR_DEG == 3.0
    assert c.max_db <= 0.5 and c.max_deg <= 3.0 and c.passes
    assert c.max_db <= 1.5e-3 and c.max_deg <= 0.02
    assert c.reduced_max_db <= 0.5 and c.reduced_max_deg <= 3.0
    # the reduced model has (40)'s order and poles (4 digits)
    # 6 joint angles and speeds, integral, filter, error, held command, 6 speeds before
    assert paper_lin.reduced.nstates == 4 and paper_lin.full.nstates == 22
    # the slow poles to 4 digits; the fast governor pole (-1439 rad/s) is stepped at second
    # order (lam dt = 0.068 per physics step; evvt_mj.physics.governor, "Time stepping"): measured
    # -1436 rad/s, 0.2 % off (exact under the former zero-order-hold scheme)
    s, sr = np.sort(paper_lin.poles_s.real), np.sort(c.reference_poles_s.real)
    assert np.allclose(s[1:], sr[1:], rtol=1e-4, atol=1e-6)  # -15.9, -0.098, 0 rad/s
    assert s[0] == pytest.approx(sr[0], rel=0.01)  # -1439 rad/s


def test_integrator_gain_is_2k_eq40(paper_lin):
    """lim (z-1) H(z)/T = (40)'s velocity gain 2 k = 6 crank deg/s per deg/s (rtol 1e-3)."""
    z, gain = paper_lin.integrator
    assert abs(z - 1.0) < 1e-6
    assert gain == pytest.approx(6.0, rel=GAIN_RTOL)


def test_bench_preset_against_its_own_analytic_plant():
    """The bench preset against its own analytic plant in the form of (40): same bar.
    The difference is the time stepping's, second order: 1.6e-3 dB and 6.8e-4 deg at the
    default dt 1e-4 s, 4 times less at 5e-5 s; the regression bounds 1.6e-2 dB and 2e-3
    deg."""
    lin = linearize(bench(), rpm=3000.0, phase_deg=10.0)
    c = compare_with_plant(lin)
    assert c.max_db <= 0.5 and c.max_deg <= 3.0
    assert c.max_db <= 1.6e-2 and c.max_deg <= 2e-3
    assert lin.integrator[1] == pytest.approx(6.0, rel=GAIN_RTOL)
    assert lin.reduced.nstates == 3  # integral-only governor: no filter mode


def test_linearize_rejects_bad_operating_points():
    with pytest.raises(ValueError, match="rpm"):
        linearize(paper(), rpm=0.0)
    with pytest.raises(ValueError, match="phasing range"):
        linearize(paper(), phase_deg=0.0)
    with pytest.raises(ValueError, match="period_s"):
        linearize(paper(), period_s=1.234e-4)
    with pytest.raises(ValueError, match="governor"):
        linearize(paper(governor__enabled=False))


def test_cli_linearize_json(tmp_path, capsys):
    out = tmp_path / "lin.json"
    assert main(["linearize", "--rpm", "1500", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "dB" in text and "integrator" in text and "pass" in text
    doc = json.loads(out.read_text())
    A, B, C, D = (np.array(doc[k]) for k in ("A", "B", "C", "D"))
    assert A.shape == (22, 22) and B.shape == (22, 1) and C.shape == (1, 22) and D.shape == (1, 1)
    assert doc["dt"] == 0.005 and doc["comparison"]["passes"]
    assert doc["integrator_gain"] == pytest.approx(6.0, rel=GAIN_RTOL)
    assert "units" in doc and "poles_z" in doc and "eq40" in doc


@pytest.mark.parametrize(
    "args",
    [
        ["--rpm", "0"],
        ["--phase", "50"],
        ["--phase", "-1"],
        ["--period", "0.00502"],
        ["--preset", "nope"],
    ],
)
def test_cli_linearize_bad_arguments_exit_2(args, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(["linearize", *args])
        raise SystemExit(code)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "error" in err


# -- the verdict: both bars must hold ------------------------------------------------------


def _comparison(max_db, max_deg, **bars):
    """A :class:`~evvt_mj.ident.linearize.Comparison` with the given largest differences
    [dB], [deg] (and bars, default 0.5 dB and 3 deg); the responses are placeholders."""
    from evvt_mj.ident import Comparison

    w = np.array([0.1, 1.0, 300.0])
    h = np.ones(3, dtype=complex)
    z = np.array([1.0, 0.9995, 0.92, 7.6e-4])
    return Comparison(
        omega=w,
        identified=h,
        reference=h,
        max_db=max_db,
        max_deg=max_deg,
        at_db=1.0,
        at_deg=300.0,
        reduced_max_db=max_db,
        reduced_max_deg=max_deg,
        reference_sys=None,
        reference_poles_z=z,
        reference_poles_s=np.array([0.0, -0.098, -15.9, -1439.0]),
        reference_integrator_gain=6.0,
        **bars,
    )


@pytest.mark.parametrize(
    "max_db, max_deg, passes",
    [
        (1.35e-4, 1.7e-3, True),  # both within (the paper preset's measured figures)
        (0.5, 3.0, True),  # both on their bar: the bars are inclusive
        (0.75, 1.25, False),  # magnitude misses, phase within
        (0.25, 4.5, False),  # magnitude within, phase misses
        (0.75, 4.5, False),  # both miss
        (0.5000001, 3.0, False),  # just over either bar
        (0.5, 3.0000001, False),
    ],
)
def test_comparison_passes_only_within_both_bars(max_db, max_deg, passes):
    c = _comparison(max_db, max_deg)
    assert (c.bar_db, c.bar_deg) == (BAR_DB, BAR_DEG) == (0.5, 3.0)
    assert c.passes is passes


def test_comparison_passes_against_its_own_bars():
    """``passes`` reads the comparison's bar fields, not the module's defaults."""
    assert _comparison(0.75, 4.5, bar_db=1.0, bar_deg=5.0).passes is True
    assert _comparison(0.75, 4.5, bar_db=1.0, bar_deg=4.0).passes is False
    assert _comparison(0.75, 4.5, bar_db=0.7, bar_deg=5.0).passes is False
    assert _comparison(0.25, 1.0, bar_db=0.2, bar_deg=0.5).passes is False


def _fake_linearisation():
    """What `evvt linearize` reads of a LinearModel (the paper preset's figures at
    1500 rpm, rounded), without the 2 s of finite differences."""
    from types import SimpleNamespace

    return SimpleNamespace(
        phase_deg=22.5,
        period_s=5e-3,
        physics_steps=100,
        timestep_s=5e-5,
        full=SimpleNamespace(nstates=22),
        reduced=SimpleNamespace(nstates=4),
        integrator=(complex(0.999999998), 6.00003),
        poles_z=np.array([0.999999998, 0.9995, 0.9236, 7.6e-4]),
        poles_s=np.array([-4.7e-7, -0.0983, -15.9, -1436.0]),
    )


@pytest.mark.parametrize(
    "max_db, max_deg, code, message",
    [
        (0.25, 1.25, 0, None),
        (
            0.75,
            1.25,
            1,
            "evvt linearize: the linearisation differs from (40) by 0.75 dB, 1.25 deg "
            "(bar 0.5 dB, 3 deg)",
        ),
        (
            0.25,
            4.5,
            1,
            "evvt linearize: the linearisation differs from (40) by 0.25 dB, 4.5 deg "
            "(bar 0.5 dB, 3 deg)",
        ),
        (
            0.75,
            4.5,
            1,
            "evvt linearize: the linearisation differs from (40) by 0.75 dB, 4.5 deg "
            "(bar 0.5 dB, 3 deg)",
        ),
    ],
)
def test_cli_linearize_verdict_and_exit_status(monkeypatch, capsys, max_db, max_deg, code, message):
    """`evvt linearize` says pass and exits 0 only if both bars hold; otherwise FAIL on
    stdout, exit 1 and one line on stderr naming both figures and both bars.  The
    linearisation and the comparison are fakes (the verdict is all that is tested)."""
    import importlib

    mod = importlib.import_module("evvt_mj.ident.linearize")  # the module, not the function
    lin = _fake_linearisation()
    calls = []

    def fake_linearize(p, rpm, phase, period, preset=""):
        calls.append((rpm, phase, period, preset))
        return lin

    def fake_compare(got):
        assert got is lin
        return _comparison(max_db, max_deg)

    monkeypatch.setattr(mod, "linearize", fake_linearize)
    monkeypatch.setattr(mod, "compare_with_plant", fake_compare)
    assert main(["linearize", "--rpm", "1500"]) == code
    assert calls == [(1500.0, None, 5e-3, "paper")]
    out, err = capsys.readouterr()
    verdict = [ln for ln in out.splitlines() if ln.startswith("against (40)")]
    assert len(verdict) == 1
    assert verdict[0].endswith(
        f"max {max_db:.3g} dB (at 1 rad/s), max {max_deg:.3g} deg "
        f"(at 300 rad/s); bar 0.5 dB, 3 deg: " + ("pass" if code == 0 else "FAIL")
    )
    if message is None:
        assert err == "" and "FAIL" not in out
    else:
        assert err == message + "\n" and "pass" not in verdict[0]
