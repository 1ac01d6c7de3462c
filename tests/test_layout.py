"""The house rules of the layout, read from the source (ast), not from what happens to be
imported at run time:

* the core library (``evvt_mj`` outside its subpackages) imports none of
  ``evvt_mj.ident``, ``evvt_mj.render``, ``evvt_mj.studies``, ``evvt_mj.sweep``,
  ``evvt_mj.cli``, nor ``controllers`` (the closed loop takes any object with the
  controller interface);
* ``evvt_mj.ident`` imports none of render, studies, sweep, cli;
* ``evvt_mj.render`` imports none of studies, sweep, cli;
* ``evvt_mj.studies`` imports neither the sweep nor the cli;
* ``evvt_mj.sweep`` (above core, ``controllers`` and render; beside studies) imports
  neither studies nor the cli (the cli builds its runs from it);
* ``controllers`` imports neither ``evvt_mj`` nor ``mujoco``;
* no import cycle, counting imports inside functions too.

Every import counts wherever it stands (module level or inside a function), and so does
``importlib.import_module("...")`` with a literal name.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("evvt_mj", "controllers")
#: layer -> layers (or top-level packages) it must not import
FORBIDDEN = {
    "core": {"ident", "render", "studies", "sweep", "cli", "controllers"},
    "ident": {"render", "studies", "sweep", "cli"},
    "render": {"studies", "sweep", "cli"},
    "studies": {"sweep", "cli"},
    "sweep": {"studies", "cli"},
    "cli": set(),
    "controllers": {"evvt_mj", "mujoco"},
}
SUBPACKAGES = ("ident", "render", "studies", "sweep", "cli")


def module_name(root: Path, path: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def layer(module: str) -> str:
    parts = module.split(".")
    if parts[0] == "controllers":
        return "controllers"
    if parts[0] != "evvt_mj":
        return parts[0]                      # a third-party package
    return parts[1] if len(parts) > 1 and parts[1] in SUBPACKAGES else "core"


def _resolve(module: str, is_package: bool, level: int, name: str | None) -> str:
    base = module.split(".") if is_package else module.split(".")[:-1]
    if level > 1:
        base = base[:len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def imports_of(root: Path, path: Path, known: set[str]) -> set[str]:
    """Every module ``path`` imports: absolute names; for ``from X import y`` the module
    ``X.y`` when that is a module of the tree, else ``X``."""
    mod = module_name(root, path)
    tree = ast.parse(path.read_text(), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            src = (_resolve(mod, path.name == "__init__.py", node.level, node.module)
                   if node.level else node.module)
            subs = {f"{src}.{a.name}" for a in node.names} & known
            out.update(subs or {src})
            if subs and src in known and len(subs) < len(node.names):
                out.add(src)
        elif (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", ""))
              == "import_module" and node.args and isinstance(node.args[0], ast.Constant)):
            out.add(node.args[0].value)
    out.discard(mod)
    return out


def graph(root: Path, packages=PACKAGES) -> dict[str, set[str]]:
    files = [p for pkg in packages for p in sorted((root / pkg).rglob("*.py"))]
    known = {module_name(root, p) for p in files}
    return {module_name(root, p): imports_of(root, p, known) for p in files}


def violations(g: dict[str, set[str]]) -> list[str]:
    out = []
    for mod, deps in sorted(g.items()):
        banned = FORBIDDEN[layer(mod)]
        for d in sorted(deps):
            top = d.split(".")[0]
            if layer(d) in banned or top in banned:
                out.append(f"{mod} ({layer(mod)}) imports {d} ({layer(d)})")
    return out


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles among the tree's modules (Tarjan's strongly connected components
    of more than one module, or a module importing itself)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in g:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


# -- the rules on this repository -------------------------------------------------------------

def test_layers_import_only_downwards():
    assert violations(graph(ROOT)) == []


def test_no_import_cycle():
    assert cycles(graph(ROOT)) == []


def test_every_layer_is_present():
    """The rules above mean something only if the layers exist and the graph sees the
    imports between them (lazy ones included)."""
    g = graph(ROOT)
    layers = {layer(m) for m in g}
    assert layers == {"core", "ident", "render", "studies", "sweep", "cli", "controllers"}
    assert "evvt_mj.render.animation" in g["evvt_mj.cli.animate"]        # import_module("...")
    assert "evvt_mj.studies.simstudy" in g["evvt_mj.cli.reproduce"]      # inside run()
    assert "evvt_mj.analytic" in g["evvt_mj.presets"]
    assert "evvt_mj.sweep.runs" in g["evvt_mj.cli._run"]                 # runs built once
    assert "evvt_mj.render.sweepfigures" in g["evvt_mj.sweep.report"]
    assert "evvt_mj.presets" not in g["evvt_mj.analytic"]


# -- the checker itself, on small made-up trees ------------------------------------------------

def _tree(tmp_path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    for pkg in PACKAGES:
        (tmp_path / pkg).mkdir(exist_ok=True)
        (tmp_path / pkg / "__init__.py").touch()
    return tmp_path


@pytest.mark.parametrize("files, expected", [
    ({"evvt_mj/closedloop.py": "def f():\n    import controllers\n"},
     "evvt_mj.closedloop (core) imports controllers (controllers)"),
    ({"evvt_mj/model.py": "from .studies import simstudy\n",
      "evvt_mj/studies/__init__.py": "", "evvt_mj/studies/simstudy.py": ""},
     "evvt_mj.model (core) imports evvt_mj.studies.simstudy (studies)"),
    ({"evvt_mj/model.py": "def f():\n    from .render.figures import save\n",
      "evvt_mj/render/__init__.py": "", "evvt_mj/render/figures.py": ""},
     "evvt_mj.model (core) imports evvt_mj.render.figures (render)"),
    ({"evvt_mj/studies/__init__.py": "", "evvt_mj/cli/__init__.py": "",
      "evvt_mj/studies/x.py": "from ..cli import main\n"},
     "evvt_mj.studies.x (studies) imports evvt_mj.cli (cli)"),
    ({"evvt_mj/ident/__init__.py": "", "evvt_mj/ident/e.py": "import evvt_mj.render.a\n",
      "evvt_mj/render/__init__.py": "", "evvt_mj/render/a.py": ""},
     "evvt_mj.ident.e (ident) imports evvt_mj.render.a (render)"),
    ({"evvt_mj/studies/__init__.py": "", "evvt_mj/sweep/__init__.py": "",
      "evvt_mj/studies/x.py": "from ..sweep import run_sweep\n"},
     "evvt_mj.studies.x (studies) imports evvt_mj.sweep (sweep)"),
    ({"evvt_mj/sweep/__init__.py": "", "evvt_mj/sweep/s.py": "from ..studies import simstudy\n",
      "evvt_mj/studies/__init__.py": "", "evvt_mj/studies/simstudy.py": ""},
     "evvt_mj.sweep.s (sweep) imports evvt_mj.studies.simstudy (studies)"),
    ({"evvt_mj/render/__init__.py": "", "evvt_mj/sweep/__init__.py": "",
      "evvt_mj/render/r.py": "def f():\n    import evvt_mj.sweep.spec\n",
      "evvt_mj/sweep/spec.py": ""},
     "evvt_mj.render.r (render) imports evvt_mj.sweep.spec (sweep)"),
    ({"controllers/pd.py": "import mujoco\n"}, "controllers.pd (controllers) imports mujoco (mujoco)"),
    ({"controllers/pd.py": "from evvt_mj.params import EVVTParams\n"},
     "controllers.pd (controllers) imports evvt_mj.params (core)"),
    ({"evvt_mj/sim.py": "import importlib\nimportlib.import_module('evvt_mj.cli.view')\n",
      "evvt_mj/cli/__init__.py": "", "evvt_mj/cli/view.py": ""},
     "evvt_mj.sim (core) imports evvt_mj.cli.view (cli)"),
])
def test_checker_sees_a_forbidden_import(tmp_path, files, expected):
    assert expected in violations(graph(_tree(tmp_path, files)))


def test_checker_allows_the_permitted_directions(tmp_path):
    root = _tree(tmp_path, {
        "evvt_mj/params.py": "", "evvt_mj/studies/__init__.py": "",
        "evvt_mj/studies/s.py": "from ..params import X\nfrom controllers import pd\n",
        "evvt_mj/render/__init__.py": "", "evvt_mj/render/f.py": "",
        "evvt_mj/sweep/__init__.py": "",
        "evvt_mj/sweep/w.py": "from ..params import X\nfrom ..render import f\nfrom controllers import pd\n",
        "evvt_mj/cli/__init__.py": "from ..studies import s\nfrom ..sweep import w\n",
        "controllers/pd.py": "import numpy\n"})
    assert violations(graph(root)) == []


def test_checker_finds_a_cycle_through_a_lazy_import(tmp_path):
    root = _tree(tmp_path, {"evvt_mj/params.py": "from .analytic import f\n",
                            "evvt_mj/analytic.py": "def g():\n    from . import params\n",
                            "evvt_mj/oil.py": "from . import params\n"})
    assert cycles(graph(root)) == [["evvt_mj.analytic", "evvt_mj.params"]]
