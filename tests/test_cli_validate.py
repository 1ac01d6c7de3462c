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


def test_validate_markdown_is_the_table_it_prints(tmp_path, monkeypatch, capsys):
    """--markdown writes the same rows as one Markdown table (pipes in a quantity escaped),
    the pass/fail count and the error note; nothing else is written."""
    from evvt_mj import validate

    monkeypatch.setattr(
        validate,
        "ALL_CHECKS",
        (
            validate.check_reflected_inertia,
            lambda: [
                validate.Row(
                    "eq. (8) sun", "rel. to max |Tcam| = 8.7", 1.0, 1.5, 0.5, 1.0, "N m", "rel", 2.0
                )
            ],
        ),
    )
    out = tmp_path / "v.md"
    assert main(["validate", "--markdown", str(out)]) == 0
    printed = [ln for ln in capsys.readouterr().out.splitlines() if " pass " in ln]
    lines = out.read_text().splitlines()
    assert (
        lines[0] == "| check | quantity | reference | model | unit | error | bar | kind | verdict |"
    )
    assert lines[1] == "|---|---|---|---|---|---|---|---|---|"
    table = [ln for ln in lines[2:] if ln.startswith("| ")]
    assert len(table) == len(printed) == 4  # three Jgears rows and the made-up one
    assert table[-1] == (
        "| eq. (8) sun | rel. to max \\|Tcam\\| = 8.7 | 1 | 1.5 | N m | 0.5 | 1 | rel | pass |"
    )
    assert "4 passed, 0 failed." in lines and any("rel = |model - reference|" in ln for ln in lines)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.md"]


def test_rows_markdown_gives_an_envelope_its_points():
    from evvt_mj.validate import Row, rows_markdown

    rows = [
        Row("x", "a", 1.0, 1.0, 0.0, 1.0, "deg", point="paper 30/60/15 x3 600 rpm"),
        Row("x", "b", 1.0, 3.0, 2.0, 1.0, "deg", point="bench 30/60/15 x3 600 rpm"),
    ]
    text = rows_markdown(rows, title="Envelope")
    lines = text.splitlines()
    assert lines[0] == "## Envelope" and lines[2].startswith("| operating point | check |")
    assert lines[4].startswith("| paper 30/60/15 x3 600 rpm | x | a |")
    assert lines[5].endswith("| 2 | 1 | abs | FAIL |") and "1 passed, 1 failed." in lines
