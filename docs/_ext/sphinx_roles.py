# docs/_ext/sphinx_roles.py: a griffe extension for the documentation site (mkdocs.yml).
"""Sphinx cross-reference roles in the docstrings, as mkdocstrings links.

The docstrings are numpydoc with Sphinx roles (``:func:`name```, ``:class:`~pkg.mod.Name```,
``:mod:``, ``:meth:``, ``:attr:``, ``:data:``); mkdocstrings-python renders Markdown and
would show them as written.  This extension rewrites each role, once the package is
loaded, into an optional autorefs link with the name as code: a link where the target is
documented on the site, plain code where it is not (optional links give no warning).

A name is resolved as Sphinx resolves it: a dotted path from the package's root as it
stands, else a member of the enclosing class, then of the module (an imported name to
the object it names).  ``~`` shows the last part only, as in Sphinx.
"""

from __future__ import annotations

import html
import re

import griffe

#: the roles of the Python domain that the docstrings use
ROLE = re.compile(r":(?:py:)?(func|class|meth|mod|attr|data|obj|exc|const):`(~?)([^`<>]+?)`")
ROOTS = ("evvt_mj", "controllers")


def _lookup(collection, path: str):
    try:
        return collection[path]
    except (KeyError, ValueError, griffe.AliasResolutionError, griffe.CyclicAliasError):
        return None


def _resolve(obj, name: str, collection) -> str:
    """The full path that ``name``, written in ``obj``'s docstring, stands for."""
    if name.split(".", 1)[0] in ROOTS:
        return name
    scopes = []
    cur = obj
    while cur is not None:
        scopes.append(cur)
        cur = cur.parent
    for scope in scopes:
        found = _lookup(collection, f"{scope.path}.{name}")
        if found is not None:
            try:
                return found.target_path if found.is_alias else found.path
            except griffe.AliasResolutionError:
                return found.path
    return name


def rewrite(text: str, obj, collection) -> str:
    """``text`` with every Python role replaced by an optional autorefs link."""

    def link(match: re.Match) -> str:
        short, name = match.group(2) == "~", match.group(3).strip()
        target = _resolve(obj, name.removesuffix("()"), collection)
        shown = name.rsplit(".", 1)[-1] if short else name
        return (
            f'<autoref identifier="{html.escape(target)}" optional>'
            f"<code>{html.escape(shown)}</code></autoref>"
        )

    return ROLE.sub(link, text)


class SphinxRoles(griffe.Extension):
    """Rewrite the Sphinx roles of every docstring of a loaded package."""

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs) -> None:
        seen = set()
        stack = [pkg]
        while stack:
            obj = stack.pop()
            if obj.path in seen:
                continue
            seen.add(obj.path)
            if obj.docstring is not None:
                obj.docstring.value = rewrite(obj.docstring.value, obj, loader.modules_collection)
            stack.extend(m for m in obj.members.values() if not m.is_alias)
