"""`evvt identify`: the closed-loop identification on MuJoCo and its Markov parameter
count (Table 5)."""

import json

import pytest

from evvt_mj.cli import main


@pytest.mark.slow
def test_identify_short_prbs_on_mujoco(tmp_path, capsys):
    js = tmp_path / "id.json"
    assert (
        main(["identify", "--rpm", "1500", "--prbs-order", "9", "--json", str(js), "--quiet"]) == 0
    )
    out = capsys.readouterr().out
    assert "running" not in out and "poles" in out and "residual ratio" in out
    doc = json.loads(js.read_text())
    assert len(doc["identified"]["poles"]) == 4 and len(doc["eq56"]["poles"]) == 4
    s = doc["settings"]
    assert s["preset"] == "bench" and s["plant"] == "mujoco" and s["prbs_order"] == 9
    assert s["markov_default_lowered"] and s["n_markov_fast"] == 4 * s["markov_output"]
    assert doc["eq56"]["den"] == [1.0, 12.2, 159.0, -62.0, 11.0]
    assert doc["preset_plant"]["dc_gain"] is None  # integrator -> JSON null
    assert 0 < doc["residual_ratio"] < 0.5 and isinstance(doc["auto_order"], int)


def test_markov_default_is_table5_at_order_13():
    from evvt_mj.ident.experiment import markov_output_count
    from evvt_mj.studies.benchdata import TABLE5

    for rpm in (1000, 1500):
        assert markov_output_count(None, TABLE5[rpm]["prbs_order"], float(rpm), 4) == (
            TABLE5[rpm]["markov"],
            False,
        )
    n, lowered = markov_output_count(None, 9, 1500.0, 4)
    assert lowered and 2 <= n < 100
    assert markov_output_count(25, 9, 1500.0, 4) == (25, False)
    with pytest.raises(ValueError, match=r"^n_markov_output = 100: .*use at most"):
        markov_output_count(100, 9, 1500.0, 4)
