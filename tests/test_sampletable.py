"""The table of the built-in presets' sampled laws (controllers._sampled): python-control's
coefficients bit for bit, and the same controllers with and without it (that the default
run then loads no python-control: tests/test_cli_main.py)."""

import numpy as np
import pytest

import controllers as c
from controllers import _sampled, linear, registry, sampletable

T = c.DEFAULT_PERIOD_S
FIELDS = ("A", "B", "C", "D", "num", "den")


def _bits(value) -> bytes:
    return np.asarray(value, dtype=float).tobytes()


def _variants():
    out = []
    for name in registry.REGISTRY:
        out.append((name, {}))
        if name in ("pdff", "occ"):
            out.append((name, {"ff_tau_s": 0.0}))
    return out


@pytest.fixture
def no_table(monkeypatch):
    """The table emptied: every law is sampled by python-control."""
    monkeypatch.setattr(_sampled, "TABLE", {})


def test_table_is_what_python_control_gives():
    fresh = sampletable.table()
    assert sorted(fresh) == sorted(_sampled.TABLE)
    for key, entry in fresh.items():
        stored = _sampled.TABLE[key]
        assert stored["method"] == entry["method"]
        for f in FIELDS:  # bit for bit, -0.0 included
            assert _bits(stored[f]) == _bits(entry[f]), (key, f)
            assert np.shape(stored[f]) == np.shape(entry[f]), (key, f)


def test_table_covers_the_presets_and_the_command_lines_ff_tau():
    keys = {linear.law_key(*law) for law in sampletable.preset_laws()}
    assert keys == set(_sampled.TABLE)
    laws = {eval(k)[0] for k in keys}  # the keys are reprs of tuples
    assert ("derivative", 0.0, T) in laws and ("derivative", c.PAPER_FF_TAU_S, T) in laws
    assert ("tf", c.PAPER_OCC_NUM, c.PAPER_OCC_DEN) in laws
    assert ("tf", c.BENCH_OCC_NUM, c.BENCH_OCC_DEN) in laws
    assert ("pd", c.PAPER_PD_KP, c.PAPER_PD_KD, T / 2, T, "error") in laws


def _parts(ctl):
    return list(sampletable._discrete_tfs(ctl))


@pytest.mark.parametrize("name, kw", _variants())
def test_preset_with_table_steps_as_without(name, kw, monkeypatch):
    fast = registry.make(name, **kw)
    monkeypatch.setattr(_sampled, "TABLE", {})
    slow = registry.make(name, **kw)
    assert repr(fast) == repr(slow)
    for a, b in zip(_parts(fast), _parts(slow), strict=True):
        assert a._systems is None and b._systems is not None  # table; python-control
        for x, y in ((a._A, b._A), (a._b, b._b), (a._c, b._c)):
            assert x.tobytes() == y.tobytes() and x.shape == y.shape and x.strides == y.strides
        assert _bits(a._d) == _bits(b._d) and a.integrating == b.integrating
        assert a._one == b._one and a.law == b.law
    rng = np.random.default_rng(7)
    fast.reset(10.0, 12.0, 750.0)
    slow.reset(10.0, 12.0, 750.0)
    for r, m, w in rng.normal(0.0, 20.0, size=(300, 3)):
        assert _bits(fast.update(r, m, 750.0 + w)) == _bits(slow.update(r, m, 750.0 + w))


def test_python_control_systems_of_a_table_law_on_first_use(no_table):
    slow = c.DiscreteTF.from_coefficients(c.PAPER_OCC_NUM, c.PAPER_OCC_DEN, T)
    _sampled.TABLE.update(sampletable.table())
    fast = c.DiscreteTF.from_coefficients(c.PAPER_OCC_NUM, c.PAPER_OCC_DEN, T)
    assert fast._systems is None
    assert fast.continuous.dt == 0 and fast.discrete.dt == T
    for f in ("num", "den"):
        assert _bits(getattr(fast.continuous, f)[0][0]) == _bits(getattr(slow.continuous, f)[0][0])
        assert _bits(getattr(fast.discrete, f)[0][0]) == _bits(getattr(slow.discrete, f)[0][0])
    for m in "ABCD":
        assert _bits(getattr(fast.state_space, m)) == _bits(getattr(slow.state_space, m))
    # a law given in discrete time (the backward difference) has no continuous system
    d = c.ReferenceSlope(tau_s=0.0, period_s=T).discrete_tf
    assert d._systems is None and d.continuous is None and d.discrete.dt == T


def test_law_key_is_exact_and_refuses_what_is_not_a_number():
    k = linear.law_key(("tf", (1, 2), (1.0, 3)), "tustin", 0.005)
    assert k == repr((("tf", (1.0, 2.0), (1.0, 3.0)), "tustin", 0.005))
    assert linear.law_key(("tf", np.array([1.0, 2.0]), [1, 3]), "tustin", 5e-3) == k
    assert linear.law_key(("tf", (1, 2), (1, 3)), "tustin", 0.0050000000000001) != k
    assert linear.law_key(("tf", ("1", 2), (1, 3)), "tustin", 0.005) != k
    for bad in ((True, 2), (None, 2), (object(), 2)):
        assert linear.law_key(("tf", bad, (1, 3)), "tustin", 0.005) is None
    assert linear.law_key(("tf", (1, 2), (1, 3)), None, 0.005) is None
    assert linear.law_key(("tf", (1, 2), (1, 3)), "tustin", True) is None


def test_laws_off_the_table_are_sampled_by_python_control():
    pd = c.PD(5.0, 0.01, period_s=T)
    assert pd.discrete_tf._systems is not None and pd.discrete_tf.law == (
        "pd",
        5.0,
        0.01,
        T / 2,
        T,
        "error",
    )
    with pytest.raises(TypeError, match="numerator and denominator"):  # python-control's word
        c.DiscreteTF.from_coefficients(["113.6"], [1.0, 1.0], T)
    with pytest.raises(ValueError, match="kind must be one of"):
        c.DiscreteTF.from_law(("pid", 1.0), T)
    with pytest.raises(ValueError, match="tau_s = -1"):
        c.ReferenceSlope(tau_s=-1, period_s=T)
    with pytest.raises(ValueError, match="method = 'bogus'"):
        c.paper_occ_ff(method="bogus")
    with pytest.raises(ValueError, match="gain = nan"):
        c.DiscreteTF.from_coefficients(c.PAPER_OCC_NUM, c.PAPER_OCC_DEN, T, gain=float("nan"))


def test_with_slycot_the_table_is_not_used(monkeypatch):
    # python-control realises with slycot when it is installed: not the table's realisation
    monkeypatch.setattr(linear, "_slycot_present", lambda: True)
    assert registry.make("occ").parts[0]._systems is not None


def test_the_table_tool_takes_help_and_writes_atomically(tmp_path, capsys, monkeypatch):
    """``--help`` is help, not an output path (it wrote a file named --help); the table goes
    to a temporary file first."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        sampletable.main(["--help"])
    assert e.value.code == 0
    assert not (tmp_path / "--help").exists()
    out = tmp_path / "t.py"
    assert sampletable.main([str(out)]) == 0
    assert out.read_text() == sampletable.source()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.py"]
