"""Sweep specs (evvt_mj.sweep.spec): what is checked, and the runs a spec stands for."""

from __future__ import annotations

import argparse

import pytest

from evvt_mj.sim.runs import PRESET_NAMES, RUN_OPTIONS
from evvt_mj.sweep.spec import load_spec, run_id

BASE = {"base": {"preset": "bench"}, "run": {"controller": "occ-bench", "reference": "step"}}


def spec(**tables):
    d = {k: dict(v) for k, v in BASE.items()}
    for k, v in tables.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return d


@pytest.mark.parametrize(
    "tables, needle",
    [
        (
            {"axes": {"motor.resistanse": [1.0]}},
            "axes.motor.resistanse: unknown parameter; motor has the fields",
        ),
        ({"axes": {"motr.resistance": [1.0]}}, "axes.motr.resistance: unknown parameter"),
        (
            {"run": {"controller": "occ", "reference": "step", "speed": 3}},
            "run.speed: unknown run option; one of",
        ),
        ({"axes": {"rpm": []}}, "axes.rpm = []: an axis needs at least one value"),
        ({"axes": {"rpm": 800}}, "axes.rpm = 800: must be a list of values"),
        ({"axes": {"rpm": [800, 800.0]}}, "axes.rpm: 800.0 appears twice"),
        ({"axes": {"rpm": [800, -5]}}, "axes.rpm = -5: must be a finite number > 0"),
        (
            {"axes": {"controller": ["occ", "pid"]}, "run": {"reference": "step"}},
            "axes.controller = 'pid': must be one of",
        ),
        ({"axes": {"controller": ["occ"]}}, "axes.controller: also given as run.controller"),
        ({"axes": {"oil.temperature_c": ["hot"]}}, "oil.temperature_c = 'hot': must be a number"),
        (
            {"axes": {"rpm": [800]}, "run": {"controller": "occ", "rpm": 900}},
            "axes.rpm: also given as run.rpm",
        ),
        (
            {"axes": {"engine.rpm": [800]}, "run": {"controller": "occ", "rpm": 900}},
            "axes.engine.rpm: also given as run.rpm",
        ),
        (
            {"axes": {"oil.temperature_c": [0]}, "run": {"oil-temp": 25}},
            "axes.oil.temperature_c: also given as run.oil-temp",
        ),
        ({"run": {"preset": "paper"}}, "run.preset: not a run option of a sweep"),
        ({"base": {"preset": "race"}}, "base.preset = 'race': must be one of"),
        ({"base": {"preset": "bench", "rpm": 3}}, "base.rpm: unknown key; [base] holds preset"),
        ({"grid": {}}, "grid: unknown table; one of"),
        (
            {"monte_carlo": {"samples": 0, "motor.resistance": {"rel": 0.05}}},
            "monte_carlo.samples = 0: must be an integer >= 1",
        ),
        (
            {"monte_carlo": {"samples": 3, "motor.resistance": {"rel": 1.5}}},
            "monte_carlo.motor.resistance.rel = 1.5: must be a number in (0, 1)",
        ),
        (
            {"monte_carlo": {"samples": 3, "motor.resistance": {"sigma": 0.05}}},
            "unknown distribution keys ['sigma']",
        ),
        (
            {"monte_carlo": {"samples": 3, "gears.module": {"low": 2e-3, "high": 1e-3}}},
            "low must be < high",
        ),
        (
            {"monte_carlo": {"samples": 3, "gears.sun_teeth": {"rel": 0.05}}},
            "only a float parameter can be sampled (gears.sun_teeth is int)",
        ),
        ({"monte_carlo": {"samples": 3}}, "monte_carlo: no parameter to sample"),
        (
            {
                "monte_carlo": {"samples": 3, "motor.resistance": {"rel": 0.05}},
                "axes": {"motor.resistance": [1e-3]},
            },
            "monte_carlo.motor.resistance: also given as axes",
        ),
        ({"report": {"metrics": ["rise_time"]}}, "report.metrics = 'rise_time': unknown metric"),
        (
            {"report": {"limits": {"rise_s": "fast"}}},
            "report.limits.rise_s = 'fast': must be a finite",
        ),
    ],
)
def test_a_bad_spec_names_key_value_and_rule(tables, needle):
    with pytest.raises(ValueError) as e:
        load_spec(spec(**tables), source="s.toml")
    assert str(e.value).startswith("s.toml: ") and needle in str(e.value), str(e.value)


def test_a_toml_file_unquoted_dotted_keys_and_its_errors(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(
        '[base]\npreset = "bench"\noil.grade = "SAE 30"\n[run]\ncontroller = "occ-bench"\n'
        "oil_temp = 40\n[axes]\nrpm = [1500, 6000]\nmotor.voltage_limit = [1.8, 1.9]\n"
    )
    s = load_spec(f)
    assert s.base == {"oil.grade": "SAE 30"} and s.run == {
        "controller": "occ-bench",
        "oil-temp": 40.0,
    }
    assert list(s.axes) == ["rpm", "motor.voltage_limit"] and len(s) == 4
    bad = tmp_path / "b.toml"
    bad.write_text("[axes\nrpm = 1")
    with pytest.raises(ValueError, match=r"b\.toml: not valid TOML"):
        load_spec(bad)
    with pytest.raises(ValueError, match="cannot read"):
        load_spec(tmp_path / "missing.toml")


def test_grid_order_and_stable_run_ids():
    s = load_spec(spec(axes={"rpm": [800, 1500], "oil.grade": ["5W-20", "SAE 30"]}))
    runs = s.runs()
    assert [(r.point["rpm"], r.point["oil.grade"]) for r in runs] == [
        (800.0, "5W-20"),
        (800.0, "SAE 30"),
        (1500.0, "5W-20"),
        (1500.0, "SAE 30"),
    ]
    assert [r.index for r in runs] == [0, 1, 2, 3] and len({r.run_id for r in runs}) == 4
    # the id is a function of the run alone: not of its place in the sweep, the order of
    # the axes, or 800 written as an integer
    other = load_spec(spec(axes={"oil.grade": ["SAE 30"], "rpm": [800.0]})).runs()[0]
    assert other.run_id == runs[1].run_id and other.resolved == runs[1].resolved
    assert runs[1].run_id == run_id(runs[1].resolved)
    r = runs[1].resolved
    assert r == {
        "preset": "bench",
        "params": {"oil.grade": "SAE 30"},
        "scale": {},
        "run": {"controller": "occ-bench", "reference": "step", "rpm": 800.0},
    }
    changed = load_spec(
        spec(
            axes={"rpm": [800], "oil.grade": ["SAE 30"]},
            run={"controller": "occ-bench", "reference": "step", "duration": 1.0},
        )
    )
    assert changed.runs()[0].run_id != runs[1].run_id
    assert changed.fingerprint() != s.fingerprint()
    assert (
        load_spec(
            spec(
                axes={"rpm": [800, 1500], "oil.grade": ["5W-20", "SAE 30"]},
                report={"title": "other"},
            )
        ).fingerprint()
        == s.fingerprint()
    )


def test_monte_carlo_draws_are_seeded_bounded_and_the_same_at_every_point():
    mc = {
        "samples": 50,
        "seed": 7,
        "motor.resistance": {"rel": 0.05},
        "gears.module": {"low": 1.45e-3, "high": 1.55e-3},
    }
    s = load_spec(spec(axes={"rpm": [1500, 3000]}, monte_carlo=mc))
    runs = s.runs()
    assert len(runs) == 100 == len(s) and [r.sample for r in runs[:3]] == [0, 1, 2]
    first, second = runs[:50], runs[50:]
    assert [r.sampled for r in first] == [r.sampled for r in second]
    f = [r.sampled["motor.resistance"] for r in first]
    m = [r.sampled["gears.module"] for r in first]
    assert 0.95 <= min(f) < 0.97 and 1.03 < max(f) <= 1.05  # uniform over +-5 %
    assert 1.45e-3 <= min(m) and max(m) <= 1.55e-3
    assert runs[0].resolved["scale"] == {"motor.resistance": f[0]}
    assert runs[0].resolved["params"] == {"gears.module": m[0]}
    again = load_spec(spec(axes={"rpm": [1500, 3000]}, monte_carlo=mc)).runs()
    assert [r.run_id for r in again] == [r.run_id for r in runs]
    reseeded = load_spec(spec(axes={"rpm": [1500, 3000]}, monte_carlo={**mc, "seed": 8})).runs()
    assert reseeded[0].sampled != runs[0].sampled
    # a rel sample may scale a [base] value (its nominal)
    ok = load_spec(
        spec(
            base={"preset": "bench", "motor.resistance": 1e-3},
            monte_carlo={"samples": 2, "motor.resistance": {"rel": 0.1}},
        )
    )
    assert ok.runs()[0].resolved["params"] == {"motor.resistance": 1e-3}


def test_the_names_the_sweep_keeps_match_the_library_and_evvt_simulate():
    from evvt_mj.cli import build_parser
    from evvt_mj.params.presets import PRESETS

    assert PRESET_NAMES == tuple(PRESETS)
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    group = next(g for g in sub.choices["simulate"]._action_groups if g.title.startswith("run"))
    flags = {s.lstrip("-") for a in group._group_actions for s in a.option_strings}
    assert flags - {"preset", "params"} == set(RUN_OPTIONS)
