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
    preset, 0.1-300 rad/s: within 0.5 dB and 3 deg, the issue's bar (measured 1.35e-4 dB,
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
    # order (lam dt = 0.068 per physics step; evvt_mj.governor, "Time stepping"): measured
    # -1436 rad/s, 0.2 % off (exact under the former zero-order-hold scheme)
    s, sr = np.sort(paper_lin.poles_s.real), np.sort(c.reference_poles_s.real)
    assert np.allclose(s[1:], sr[1:], rtol=1e-4, atol=1e-6)       # -15.9, -0.098, 0 rad/s
    assert s[0] == pytest.approx(sr[0], rel=0.01)                   # -1439 rad/s


def test_integrator_gain_is_2k_eq40(paper_lin):
    """lim (z-1) H(z)/T = (40)'s velocity gain 2 k = 6 crank deg/s per deg/s (rtol 1e-3)."""
    z, gain = paper_lin.integrator
    assert abs(z - 1.0) < 1e-6
    assert gain == pytest.approx(6.0, rel=GAIN_RTOL)


def test_bench_preset_against_its_own_analytic_plant():
    """The bench preset against its own analytic plant in the form of (40): same bar
    (measured 3.9e-4 dB, 4.1e-5 deg; bound at 10x)."""
    lin = linearize(bench(), rpm=3000.0, phase_deg=10.0)
    c = compare_with_plant(lin)
    assert c.max_db <= 0.5 and c.max_deg <= 3.0
    assert c.max_db <= 4e-3 and c.max_deg <= 5e-4
    assert lin.integrator[1] == pytest.approx(6.0, rel=GAIN_RTOL)
    assert lin.reduced.nstates == 3          # integral-only governor: no filter mode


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


@pytest.mark.parametrize("args", [["--rpm", "0"], ["--phase", "50"], ["--phase", "-1"],
                                  ["--period", "0.00502"], ["--preset", "nope"]])
def test_cli_linearize_bad_arguments_exit_2(args, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(["linearize", *args])
        raise SystemExit(code)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "error" in err
