"""Pieces of the bench report that do not need the simulations (issue 4, item 7)."""
import numpy as np
import pytest

from evvt_mj.studies.benchdata import TABLE6, TABLE6_HZ
from evvt_mj.studies.benchreport import _table6


def _rows(shift_mag=0.0, shift_lag=0.0):
    rows = []
    for (rpm, c), v in TABLE6.items():
        for hz, m, lag in zip(TABLE6_HZ, v["mag"], v["lag_deg"]):
            rows.append({"rpm": float(rpm), "controller": c, "freq_hz": hz,
                         "mag": m + shift_mag, "lag_deg": (lag + shift_lag + 90) % 360 - 90})
    return rows


def test_table6_rms_is_zero_on_the_papers_own_numbers():
    t = _table6(_rows())
    for c in ("P", "OCC"):
        assert t[f"rms {c}"]["mag"] == pytest.approx(0.0, abs=1e-12)
        assert t[f"rms {c}"]["lag_deg"] == pytest.approx(0.0, abs=1e-9)   # 202 deg unwrapped


def test_table6_rms_measures_a_shift():
    t = _table6(_rows(shift_mag=0.1, shift_lag=-5.0))
    assert t["rms P"]["mag"] == pytest.approx(0.1)
    assert t["rms OCC"]["lag_deg"] == pytest.approx(5.0)
    np.testing.assert_allclose(t["1000 P"]["lag_deg"][-1], 197.0)
