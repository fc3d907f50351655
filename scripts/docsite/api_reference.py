"""The Python API reference: a page per package that has an ``__all__``, generated from it.

Each public class or function is rendered once by mkdocstrings (``::: home.module.Name``), on the
page of the package whose name is the longest prefix of the module defining it; every other
package that re-exports the name (``robustarm.AdaptiveRho`` is ``robustarm.control``'s) links to
it. Names that are neither (constants, type aliases) are listed with their value's kind.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from dataclasses import dataclass

from docsite.griffe_roles import markdown


@dataclass(frozen=True)
class Package:
    name: str
    doc: str
    names: tuple[str, ...]


def public_packages() -> list[Package]:
    """``robustarm`` and every sub-package with an ``__all__``, in import order."""
    import robustarm

    found = [robustarm]
    for info in pkgutil.walk_packages(robustarm.__path__, "robustarm."):
        if info.ispkg:
            found.append(importlib.import_module(info.name))
    return [
        Package(m.__name__, inspect.cleandoc(m.__doc__ or ""), tuple(m.__all__))
        for m in found
        if hasattr(m, "__all__")
    ]


def page_path(package: str) -> str:
    return f"reference/api/{package}.md"


def _documented(obj: object) -> bool:
    return (inspect.isclass(obj) or inspect.isfunction(obj)) and getattr(
        obj, "__module__", ""
    ).startswith("robustarm")


def _owner(module: str, exporters: list[str]) -> str:
    """The package that documents a name: of those exporting it, the one nearest its module."""
    near = [p for p in exporters if module == p or module.startswith(p + ".")]
    return max(near, key=len) if near else exporters[0]


def api_pages() -> dict[str, str]:
    """Page path → Markdown, the index included."""
    packages = public_packages()
    exporters: dict[int, list[str]] = {}  # id(object) -> the packages exporting it
    for package in packages:
        module = importlib.import_module(package.name)
        for name in package.names:
            exporters.setdefault(id(getattr(module, name)), []).append(package.name)
    pages: dict[str, str] = {}
    index = [
        "# Python API reference",
        "",
        "Generated from each package's `__all__` and docstrings when the site is built "
        "(mkdocstrings). Equation numbers are the seed's (the thesis *Robust Controller Design "
        "for Trajectory Tracking of Robot Manipulators in the Presence of Uncertain Dynamical "
        "Models*). The "
        "packages, top to bottom of the layers ([Design](../../design.md)):",
        "",
        "| package | public names |",
        "|---|---|",
    ]
    for package in packages:
        module = importlib.import_module(package.name)
        summary = markdown(package.doc.split("\n\n")[0].replace("\n", " "))
        index.append(
            f"| [`{package.name}`]({package.name}.md) | {len(package.names)}: "
            f"{summary.replace('|', '/')} |"
        )
        lines = [f"# `{package.name}`", "", markdown(package.doc.replace("::\n", ":\n")), ""]
        rendered, linked, other = [], [], []
        for name in package.names:
            obj = getattr(module, name)
            if not _documented(obj):
                other.append(f"| `{package.name}.{name}` | {type(obj).__name__} |")
                continue
            home = f"{obj.__module__}.{obj.__qualname__}"
            owner = _owner(obj.__module__, exporters[id(obj)])
            if owner == package.name:
                rendered.append(f"::: {home}")
            else:
                linked.append(f"| `{package.name}.{name}` | [`{home}`][{home}] |")
        if linked:
            lines += [
                "## Re-exported here",
                "",
                "| name | defined and documented at |",
                "|---|---|",
                *linked,
                "",
            ]
        if other:
            lines += ["## Other names", "", "| name | kind |", "|---|---|", *other, ""]
        if rendered:
            lines += ["## Classes and functions", ""]
            for directive in rendered:
                lines += [directive, ""]
        pages[page_path(package.name)] = "\n".join(lines) + "\n"
    pages["reference/api/index.md"] = "\n".join(index) + "\n"
    return pages
