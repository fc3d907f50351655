"""A griffe extension for the API reference: the docstrings' reST markup as Markdown.

robustarm's docstrings use reST inline markup (``:func:`simulate```, ``:class:`~a.B```, double
backticks), which mkdocstrings would show raw. This rewrites it to Markdown code spans when the
package is loaded (mkdocs.yml: ``extensions``); the docstrings themselves stay as they are, for
``help()`` and pydoc.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:func|class|mod|meth|data|attr|obj|exc):`~?([^`]+)`")


def markdown(text: str) -> str:
    """``:func:`~a.b``` → `` `b` `` (the last part where ``~`` asks for it), ``x`` → `x`."""

    def code(match: re.Match[str]) -> str:
        target = match.group(1)
        shown = target.rsplit(".", 1)[-1] if match.group(0).count("~") else target
        return f"`{shown}`"

    return ROLE.sub(code, text).replace("``", "`")


class ReSTRoles(griffe.Extension):
    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        todo: list[griffe.Object | griffe.Alias] = [pkg]
        while todo:
            obj = todo.pop()
            if obj.is_alias:
                continue
            if obj.docstring is not None:
                obj.docstring.value = markdown(obj.docstring.value)
            todo.extend(obj.members.values())
