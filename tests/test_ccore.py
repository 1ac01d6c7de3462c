"""The C core (evvt_mj/mjmodel/csrc): one definition of the userdata layout, in its header,
that the Python side reads from the compiled core."""
from __future__ import annotations

import ast
import re
from pathlib import Path

from evvt_mj.mjmodel import native

ROOT = Path(__file__).resolve().parents[1]
HEADER = native.CORE_DIR / "evvt_core.h"


def header_constants(text: str) -> dict[str, int]:
    """The integer constants of a C header: ``#define NAME <expression>`` and enumerators
    (implicit ones count on from the one before), with each expression's names taken from
    the constants before it."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    out: dict[str, int] = {}

    def value(expr: str) -> int:
        expr = expr.strip()
        if not re.fullmatch(r"[\w\s()+\-*/]+", expr):
            raise ValueError(f"not an integer expression: {expr!r}")
        return int(eval(expr.replace("/", "//"), {"__builtins__": {}}, dict(out)))

    for line in text.splitlines():
        m = re.match(r"\s*#\s*define\s+(\w+)\s+(.+)$", line)
        if m and "(" not in m.group(1):
            out[m.group(1)] = value(m.group(2))
    for body in re.findall(r"\benum\s*\w*\s*\{(.*?)\}", text, flags=re.S):
        nxt = 0
        for item in (s.strip() for s in body.split(",")):
            if not item:
                continue
            name, _, expr = item.partition("=")
            nxt = value(expr) if expr else nxt
            out[name.strip()] = nxt
            nxt += 1
    return out


def test_header_constants_parses_what_c_means():
    h = """#define A 4  /* x */
    #define B (2 * A)
    enum { X = 1, Y, Z = Y + B,  /* c */
           W };
    enum named { P = W - 1 };"""
    assert header_constants(h) == {"A": 4, "B": 8, "X": 1, "Y": 2, "Z": 10, "W": 11, "P": 10}


def test_the_extension_reports_the_header_layout():
    """Every constant of evvt_core.h, with its value, is in the compiled core's table, and
    nothing else; evvt_mj.mjmodel.native exposes each under its name without EVVT_."""
    want = header_constants(HEADER.read_text())
    assert native.LAYOUT == want
    assert want["EVVT_UD_BASE"] == want["EVVT_UD_VPREV"] == 144
    for name, v in native.LAYOUT.items():
        assert name.startswith("EVVT_")
        assert getattr(native, name[len("EVVT_"):]) == v, name
    assert native.loss_base(6) == want["EVVT_UD_BASE"] + 12
    assert native.userdata_size(6, 3) == native.loss_base(6) + want["EVVT_LOSS_HEAD"] + 3 * \
        want["EVVT_LOSS_PER_MESH"]
    assert native.MESH_KINDS == {"rigid": want["EVVT_MESH_RIGID"],
                                 "play": want["EVVT_MESH_PLAY"],
                                 "elastic": want["EVVT_MESH_ELASTIC"]}


def _python_files():
    for top in ("evvt_mj", "controllers", "tests", "tools", "scripts", "examples"):
        yield from sorted((ROOT / top).rglob("*.py"))


def test_python_takes_every_slot_from_the_core():
    """The layout names Python imports from evvt_mj.mjmodel.native or reads off it exist
    there and are the core's; no Python indexes userdata with a literal number."""
    layout = {n[len("EVVT_"):] for n in native.LAYOUT}
    slot = re.compile(r"(UD|LOSS|MAX|MESH|EVENT)_[A-Z0-9_]+$")
    used, literal = set(), []
    for path in _python_files():
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").endswith("mjmodel.native"):
                used |= {a.name for a in node.names if slot.match(a.name)}
            elif (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                  and node.value.id == "native" and slot.match(node.attr)):
                used.add(node.attr)
            elif isinstance(node, ast.Subscript):
                base = node.value
                name = base.attr if isinstance(base, ast.Attribute) else getattr(base, "id", "")
                idx = node.slice
                if (name in ("userdata", "ud", "_ud") and isinstance(idx, ast.Constant)
                        and isinstance(idx.value, int)):
                    literal.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert {"UD_CMD", "UD_INT", "UD_VPREV", "LOSS_MISSING", "EVENT_RING"} <= used
    assert used - {"MESH_KINDS"} <= layout, used - layout
    assert literal == []


def test_the_core_is_plain_c():
    """The core's files include no Python header; only the extension's module file does."""
    files = sorted(native.CORE_DIR.glob("*.[ch]"))
    assert {f.name for f in files} >= {"evvt_core.h", "governor.c", "camtorque.c", "dampers.c",
                                       "sensor.c", "losses.c", "registry.c", "callbacks.c"}
    for f in files:
        assert "Python.h" not in f.read_text(), f.name
    assert "Python.h" in (ROOT / "evvt_mj" / "mjmodel" / "_native.c").read_text()
