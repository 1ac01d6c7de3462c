"""`evvt validate`: the rows, the JSON, the exit status and the envelope's operating point."""

import json

import pytest

from evvt_mj.cli import main


def test_validate_json(tmp_path, monkeypatch, capsys):
    from evvt_mj import validate

    monkeypatch.setattr(
        validate,
        "ALL_CHECKS",
        (validate.check_paper_transfer_functions, validate.check_reflected_inertia),
    )
    out = tmp_path / "v.json"
    assert main(["validate", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    head = text.splitlines()[0].split()
    assert head == [
        "check",
        "reference",
        "model",
        "unit",
        "error",
        "tol",
        "kind",
        "verdict",
        "quantity",
    ]
    assert "abs = |model - reference|" in text and "rel = |model - reference| / scale" in text
    a01 = next(ln for ln in text.splitlines() if "A[0,1]" in ln)
    assert "-23020" in a01 and " 1/s^2 " in a01 and " rel " in a01
    doc = json.loads(out.read_text())
    assert doc["passed"] and {
        "check",
        "quantity",
        "reference",
        "model",
        "unit",
        "kind",
        "scale",
        "error",
        "tolerance",
        "verdict",
    } <= set(doc["rows"][0])


def test_validate_fails_with_status_1(monkeypatch):
    from evvt_mj import validate

    monkeypatch.setattr(
        validate, "ALL_CHECKS", (lambda: [validate.Row("x", "y", 1.0, 2.0, 1.0, 0.1, "deg")],)
    )
    assert main(["validate"]) == 1


@pytest.mark.slow
def test_validate_envelope_prints_the_operating_point(monkeypatch, capsys, tmp_path):
    from evvt_mj import validate
    from evvt_mj.params.presets import paper

    monkeypatch.setattr(
        validate.envelope,
        "envelope_points",
        lambda: iter([("paper 30/60/15 x3 1500 rpm", paper(), 1500.0)]),
    )
    js = tmp_path / "v.json"
    code = main(["validate", "--envelope", "--json", str(js)])
    out = capsys.readouterr().out
    assert "operating point" in out and "paper 30/60/15 x3 1500 rpm" in out
    doc = json.loads(js.read_text())
    assert doc["envelope"] and all(r["point"] == "paper 30/60/15 x3 1500 rpm" for r in doc["rows"])
    assert code == (0 if doc["passed"] else 1)
