"""tools/mutants.py stays runnable: every mutant's text occurs exactly once in its file
(the tool stops at the first that does not; code that moves must take its mutant along)."""

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location("evvt_mutants", ROOT / "tools" / "mutants.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["evvt_mutants"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_every_mutant_applies_exactly_once_and_names_its_tests():
    tool = _tool()
    assert len(tool.MUTANTS) >= 25
    for m in tool.MUTANTS:
        text = (ROOT / m.path).read_text()
        assert text.count(m.old) == 1, (m.name, m.path, text.count(m.old))
        assert m.old != m.new and m.tests
        for t in m.tests:
            assert (ROOT / t.split("::")[0]).is_file(), (m.name, t)
