"""Parameter files: EVVTParams.from_dict, the commented TOML dump and its loader."""

import tomllib
from dataclasses import fields

import pytest

from evvt_mj.params.groups import _GROUPS, EVVTParams
from evvt_mj.params.paramfile import dump_toml, field_docs, load_toml, toml_preset
from evvt_mj.params.presets import PRESETS, bench, paper

# --- EVVTParams.from_dict ------------------------------------------------------------


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_from_dict_inverts_as_dict(preset):
    p = PRESETS[preset]()
    assert EVVTParams.from_dict(p.as_dict()) == p


def test_from_dict_missing_groups_and_fields_take_defaults():
    p = EVVTParams.from_dict({"engine": {"rpm": 2000}, "sensor": {}})
    assert p.engine.rpm == 2000.0 and isinstance(p.engine.rpm, float)  # int -> float
    assert p.engine.ring_servo_gain == EVVTParams().engine.ring_servo_gain
    assert p.gears == EVVTParams().gears and p.sensor == EVVTParams().sensor


@pytest.mark.parametrize(
    "d, message",
    [
        ({"motor": {"resistence": 1.0}}, "motor.resistence: unknown field; one of ["),
        ({"gear": {}}, "params.gear: unknown parameter group; one of ["),
        ({"motor": {"resistance": -1.0}}, "motor.resistance = -1.0: must be a finite number > 0"),
        ({"motor": {"resistance": "1"}}, "motor.resistance = '1': must be a number"),
        ({"gears": {"sun_teeth": 30.0}}, "gears.sun_teeth = 30.0: must be an integer"),
        ({"cam": {"enabled": 1}}, "cam.enabled = 1: must be true or false"),
        ({"oil": {"grade": 5}}, "oil.grade = 5: must be a string"),
        ({"motor": 3}, "params.motor = 3: must be a mapping"),
    ],
)
def test_from_dict_errors_name_the_field(d, message):
    with pytest.raises(ValueError) as e:
        EVVTParams.from_dict(d)
    assert str(e.value).startswith(message), str(e.value)


# --- TOML --------------------------------------------------------------------------


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_dump_load_round_trip(preset, tmp_path):
    p = PRESETS[preset]()
    f = tmp_path / "p.toml"
    f.write_text(dump_toml(p, preset))
    assert load_toml(f) == p
    assert toml_preset(f) == preset
    assert load_toml(f, base=PRESETS[sorted(set(PRESETS) - {preset})[0]]()) == p  # complete


def test_dump_without_preset_round_trips_on_any_base(tmp_path):
    p = bench(oil__temperature_c=90.0, gears__n_planets=1)
    f = tmp_path / "p.toml"
    f.write_text(dump_toml(p))
    assert toml_preset(f) is None and load_toml(f) == p


def test_dump_comments_every_field_with_its_unit():
    text = dump_toml(paper(), "paper")
    lines = text.splitlines()
    assert lines[0].startswith("# EVVT model parameters: the paper preset")
    assert any("evvt simulate --params FILE" in line for line in lines[:6])
    assert 'preset = "paper"' in lines
    assert "# Armature resistance Rm [Ohm]." in lines
    doc = tomllib.loads(text)
    for g, cls in _GROUPS.items():
        assert f"[{g}]" in lines and set(doc[g]) == {f.name for f in fields(cls)}
        for f in fields(cls):
            i = next(
                k
                for k, line in enumerate(lines)
                if line.startswith(f"{f.name} = ") and k > lines.index(f"[{g}]")
            )
            assert lines[i - 1].startswith("# "), (g, f.name)  # a comment above


@pytest.mark.parametrize("cls", list(_GROUPS.values()), ids=list(_GROUPS))
def test_every_field_is_documented(cls):
    """The dump's comments come from the numpydoc Parameters sections: none may miss."""
    docs = field_docs(cls)
    for f in fields(cls):
        assert docs.get(f.name), f"{cls.__name__}.{f.name} is not in its docstring"


def test_partial_file_overrides_only_its_fields(tmp_path):
    f = tmp_path / "part.toml"
    f.write_text('preset = "bench"\n[oil]\ntemperature_c = 90\n[sensor]\nslots = 8\n')
    p = load_toml(f)
    assert p == bench().replace(oil__temperature_c=90.0, sensor__slots=8)
    assert load_toml(f, base=paper()) == paper().replace(oil__temperature_c=90.0, sensor__slots=8)
    g = tmp_path / "nopreset.toml"
    g.write_text("[engine]\nrpm = 2500.0\n")
    assert load_toml(g) == paper().replace(engine__rpm=2500.0)


@pytest.mark.parametrize(
    "text, message",
    [
        ("[motor]\nresistance = -1.0\n", "motor.resistance = -1.0: must be a finite number > 0"),
        ("[motor]\nresistence = 1.0\n", "motor.resistence: unknown field; one of ["),
        ("[motr]\nresistance = 1.0\n", "motr: unknown key; one of ['preset', 'gears'"),
        ("motor = 1\n", "motor = 1: must be a table ([motor])"),
        ('preset = "race"\n', "preset = 'race': must be one of ['bench', 'paper']"),
        ("[gears]\nring_teeth = 61\n", "gears.ring_teeth = 61: assembly condition"),
        ("[oil]\ngrade = 'SAE 99'\n", "oil.grade = 'SAE 99': must be one of"),
        ("[motor\n", "not valid TOML: "),
    ],
)
def test_bad_file_names_file_key_and_value(text, message, tmp_path):
    f = tmp_path / "params.toml"
    f.write_text(text)
    with pytest.raises(ValueError) as e:
        load_toml(f)
    msg = str(e.value)
    assert msg.startswith(f"{f}: {message}"), msg
    assert "\n" not in msg


def test_missing_file_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        load_toml(tmp_path / "nope.toml")


def test_dump_header_lists_changes_from_the_preset():
    text = dump_toml(bench(oil__temperature_c=90.0, sensor__slots=8), "bench")
    head = " ".join(line[2:] for line in text.splitlines()[:3])
    assert (
        "the bench preset (evvt_mj.params.presets.bench()) with 2 changes: oil.temperature_c, sensor.slots"
        in head
    )
    with pytest.raises(ValueError, match="preset_name"):
        dump_toml(paper(), "race")


def test_every_field_has_its_own_comment_with_its_unit():
    """One comment per field (not "Planet pin journal [m]." for three), a unit
    in brackets on every numeric field, the bounds on an ``Allowed:`` line, and the paper
    cited (never the restatement "SPEC.md", which is not in the repository)."""
    from evvt_mj.params.fields import field_bounds

    text = dump_toml(paper(), "paper")
    assert "SPEC" not in text
    lines = text.splitlines()
    for g, cls in _GROUPS.items():
        start = lines.index(f"[{g}]")
        comments = {}
        for f in fields(cls):
            i = next(k for k in range(start, len(lines)) if lines[k].startswith(f"{f.name} = "))
            j = i
            while lines[j - 1].startswith("#"):  # up to the previous field's line
                j -= 1
            block = lines[j:i]
            allowed = [b for b in block if b.startswith("# Allowed:")]
            own = " ".join(b[2:] for b in block if not b.startswith("# Allowed:"))
            comments[f.name] = own
            if f.type in ("int", "float"):
                assert "[" in own and "]" in own, (g, f.name, own)
            b = field_bounds(f)
            assert allowed == ([f"# Allowed: {b.text()}."] if b else []), (g, f.name, block)
        assert len(set(comments.values())) == len(comments), (g, comments)
