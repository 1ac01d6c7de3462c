"""Pieces of the bench report that do not need the simulations."""

import numpy as np
import pytest

from evvt_mj.studies.benchdata import TABLE6, TABLE6_HZ
from evvt_mj.studies.benchreport import _table6


def _rows(shift_mag=0.0, shift_lag=0.0):
    rows = []
    for (rpm, c), v in TABLE6.items():
        for hz, m, lag in zip(TABLE6_HZ, v["mag"], v["lag_deg"]):
            rows.append(
                {
                    "rpm": float(rpm),
                    "controller": c,
                    "freq_hz": hz,
                    "mag": m + shift_mag,
                    "lag_deg": (lag + shift_lag + 90) % 360 - 90,
                }
            )
    return rows


def test_table6_rms_is_zero_on_the_papers_own_numbers():
    t = _table6(_rows())
    for c in ("P", "OCC"):
        assert t[f"rms {c}"]["mag"] == pytest.approx(0.0, abs=1e-12)
        assert t[f"rms {c}"]["lag_deg"] == pytest.approx(0.0, abs=1e-9)  # 202 deg unwrapped


def test_table6_rms_measures_a_shift():
    t = _table6(_rows(shift_mag=0.1, shift_lag=-5.0))
    assert t["rms P"]["mag"] == pytest.approx(0.1)
    assert t["rms OCC"]["lag_deg"] == pytest.approx(5.0)
    np.testing.assert_allclose(t["1000 P"]["lag_deg"][-1], 197.0)


def test_every_headline_key_has_a_label_with_a_unit():
    """The bench headline shows what each number is and its unit, never the raw key."""
    from evvt_mj.studies.benchstudy import CONTROLLERS
    from evvt_mj.studies.benchsummary import headline, summary, summary_label

    t6 = _table6(_rows(shift_mag=0.1))
    fit = {"max_db": 0.3, "max_deg": 2.0}
    res = {
        "table6": t6,
        "occ": {"eq42": fit, "eq59": fit},
        "oil": {
            "at_25c": {"5W-20": {"rise_s": 0.3}, "SAE 30": {"rise_s": 0.48}},
            "ratio": 1.6,
            "warm_90c_ratio": 1.1,
        },
        "identification": [{"preset": "bench", "rpm": 1000.0, "fits": [{"max_db_to_preset": 0.5}]}],
    }
    s = summary(res, CONTROLLERS)
    assert "table6_rms_mag_P" in s and "rise_s_SAE 30" in s and "id_1000_max_db_to_preset" in s
    rows = headline(s)
    assert len(rows) == len(s)
    for (label, value), key in zip(rows, s):
        assert key not in label and "_" not in label, label
        assert label.count("[") == 1 and "]" in label, label  # one unit, stated
        assert float(value) == pytest.approx(s[key], rel=1e-3)
    assert (
        summary_label("table6_rms_mag_P")
        == "Table 6, P (60): RMS magnitude difference to the paper [-]"
    )
    with pytest.raises(KeyError, match="no label"):
        summary_label("table6_something_else")


def test_sim_study_claims_cells_are_sentences_not_dicts():
    """The claims table's 'ours' cell names its numbers and unit (no JSON dict)."""
    from evvt_mj.studies import simstudy

    out = simstudy.claims(simstudy._paper_result())
    assert len(out) == 4
    for c in out:
        text = c["numbers_text"]
        assert "{" not in text and "'" not in text and '"' not in text, text
        assert "crank deg" in text and "OCC w/ ff" in text, text
    assert "1500 -> 2000 rpm" in out[1]["numbers_text"]
