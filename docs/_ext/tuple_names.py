# docs/_ext/tuple_names.py: a griffe extension for the documentation site (mkdocs.yml).
"""Module-level names bound by tuple unpacking, as attributes the API pages can show.

griffe records ``A = 1`` as an attribute but not ``A, B = 1, 2``; several public constants
are written that way (``controllers.presets.PAPER_PD_KP, PAPER_PD_KD = 7.0, 0.03``), so
they and the package names that import them would be missing from the site.  This
extension adds each such name to its module as an attribute with its value's source.
"""

from __future__ import annotations

import ast

import griffe


class TupleNames(griffe.Extension):
    """Add the names of module-level ``A, B = x, y`` assignments to their module."""

    def on_module_members(self, *, node, mod: griffe.Module, agent, **kwargs) -> None:
        if not isinstance(node, ast.Module):
            return
        for stmt in node.body:
            if not (
                isinstance(stmt, ast.Assign)
                and len(stmt.targets) == 1
                and isinstance(stmt.targets[0], ast.Tuple)
            ):
                continue
            names = stmt.targets[0].elts
            values = (
                stmt.value.elts
                if isinstance(stmt.value, ast.Tuple) and len(stmt.value.elts) == len(names)
                else [None] * len(names)
            )
            for name, value in zip(names, values):
                if isinstance(name, ast.Name) and name.id not in mod.members:
                    attribute = griffe.Attribute(
                        name.id,
                        value=None if value is None else ast.unparse(value),
                        lineno=stmt.lineno,
                        endlineno=stmt.end_lineno,
                    )
                    attribute.labels.add("module-attribute")
                    mod.set_member(name.id, attribute)
