"""The experiment-file and campaign-file references, generated from the schema dataclasses.

Every key is written as its full dotted path (``controller.rho.rate``) with its type (in the
words the reader's error messages use, ``robustarm.config.reader._describe``), its default and
its unit. Descriptions and units are read from the schema itself: a field's trailing comment,
else the ``name : text`` (or ``name: text``) clause of its class's docstring; the unit is the
first ``[...]`` in that text. A table whose ``type`` key picks one of several dataclasses
(trajectory, controller, ρ law, PD+ gains, distributions) gets one block per type.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import textwrap
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union

from robustarm.config.reader import _describe


@dataclass(frozen=True)
class Key:
    """One key of a file: its dotted path, type, default, unit and description."""

    path: str
    type: str
    default: str
    unit: str
    description: str


@dataclass(frozen=True)
class Table:
    """The keys of one TOML table (for a tagged table, of one of its types)."""

    path: str
    title: str
    doc: str
    keys: tuple[Key, ...]
    array: bool = False  # [[path]]: an array of tables


def _members(annotation: Any) -> tuple[Any, ...]:
    if typing.get_origin(annotation) in (Union, types.UnionType):
        return tuple(a for a in typing.get_args(annotation) if a is not type(None))
    return (annotation,)


def _tables_in(annotation: Any) -> tuple[tuple[type, ...], bool]:
    """The dataclasses a field's value is read as, and whether it is an array of them."""
    classes = [a for a in _members(annotation) if dataclasses.is_dataclass(a)]
    if classes:
        return tuple(classes), False  # type: ignore[arg-type]
    for a in _members(annotation):
        if typing.get_origin(a) is tuple:
            inner = [c for c in _members(typing.get_args(a)[0]) if dataclasses.is_dataclass(c)]
            if inner:
                return tuple(inner), True  # type: ignore[arg-type]
    return (), False


def _tag(cls: type) -> str | None:
    hint = typing.get_type_hints(cls).get("type")
    if hint is not None and typing.get_origin(hint) is Literal:
        return str(typing.get_args(hint)[0])
    return None


def _comments(cls: type) -> dict[str, str]:
    """Each field's ``# comment`` (trailing, or the lines just above) in the sources of the
    class and its bases."""
    out: dict[str, str] = {}
    for klass in reversed(cls.__mro__[:-1]):
        out |= _own_comments(klass)
    return out


def _own_comments(cls: type) -> dict[str, str]:
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    out: dict[str, str] = {}
    above: list[str] = []  # the comment lines just above a field
    for line in source.splitlines():
        comment = re.match(r"\s+#\s*(.+)$", line)
        if comment:
            above.append(comment.group(1).strip())
            continue
        match = re.match(r"\s+(\w+)\s*:[^#=]*(?:=[^#]*)?(?:#\s*(.+))?$", line)
        if match and (match.group(2) or above):
            out[match.group(1)] = match.group(2).strip() if match.group(2) else " ".join(above)
        above = []
    return out


def _from_docstring(doc: str, name: str) -> str:
    """The clause of a docstring that describes ``name`` ("name : text;" or "name: text.")."""
    flat = " ".join(doc.split())
    start = rf"(?:^|[\s,;(])`{{0,2}}{re.escape(name)}`{{0,2}}(?:,\s*\w+)*\s?:\s"
    end = r"(?:;\s|(?<!e\.g)(?<!eq)(?<!i\.e)\.\s|\.$|$)"  # "e.g." and "eq." end no clause
    pattern = start + r"(.+?)" + end
    match = re.search(pattern, flat)
    return match.group(1).strip() if match else ""


_BARE_UNITS = {"rad", "kg", "m", "s", "N", "1"}


def _unit(text: str) -> str:
    """The first ``[...]`` that is a unit: not a key (``[[model.changes]]``) nor a word."""
    for group in re.findall(r"\[([^\[\]]+)\]", text):
        if re.fullmatch(r"[a-z_.]+", group) and group not in _BARE_UNITS:
            continue
        if "_" in group and "{" in group:  # an interval of samples, [t_{k+1}, t_{k+2})
            continue
        return group
    return ""


def _default(f: dataclasses.Field[Any]) -> str:
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
    else:
        return "required"
    if value is None:
        return "none (off)"
    if dataclasses.is_dataclass(value):
        tag = _tag(type(value))
        return f'type = "{tag}" and its defaults' if tag else "its keys' defaults"
    if isinstance(value, tuple | dict) and not value:
        return "empty (off)" if isinstance(value, tuple) else "none"
    if isinstance(value, str):
        return f'"{value}"'
    return f"{value!r}"


def _class_doc(cls: type) -> str:
    doc = cls.__doc__ or ""
    return "" if doc.startswith(f"{cls.__name__}(") else inspect.cleandoc(doc)  # dataclass default


def tables(cls: type, path: str = "", title: str = "", array: bool = False) -> list[Table]:
    """The table ``cls`` at ``path`` and every table under it, depth first."""
    hints = typing.get_type_hints(cls)
    comments = _comments(cls)
    doc = _class_doc(cls)
    keys: list[Key] = []
    below: list[Table] = []
    for f in dataclasses.fields(cls):
        if f.name.startswith("_"):
            continue
        full = f"{path}.{f.name}" if path else f.name
        description = comments.get(f.name) or _from_docstring(doc, f.name)
        classes, is_array = _tables_in(hints[f.name])
        kind = _describe(hints[f.name])
        if is_array:
            kind = f"an array of tables [[{full}]]"
        elif len(classes) > 1:
            tags = " | ".join(f'"{_tag(c)}"' for c in classes)
            kind = f"a table whose type is {tags}" + (
                " (optional)" if "None" in str(hints[f.name]) else ""
            )
        keys.append(Key(full, kind, _default(f), _unit(description), description))
        for sub in classes:
            tag = _tag(sub)
            sub_title = f'{full}, type = "{tag}"' if tag and len(classes) > 1 else full
            below += tables(sub, full, sub_title, is_array)
    return [Table(path, title or path or "The top level", doc, tuple(keys), array), *below]


def _prose(text: str) -> str:
    """reST roles and double backticks as Markdown code."""
    return re.sub(r":\w+:`~?([^`]+)`", r"`\1`", text).replace("``", "`")


def _cell(text: str) -> str:
    return _prose(text).replace("|", "\\|")


def render(all_tables: list[Table], level: int = 2) -> list[str]:
    lines: list[str] = []
    for table in all_tables:
        brackets = f"[[{table.path}]]" if table.array else f"[{table.path}]"
        heading = table.title if not table.path else table.title.replace(table.path, brackets, 1)
        lines += [f"{'#' * level} `{heading}`" if table.path else f"{'#' * level} {heading}", ""]
        if table.doc:
            lines += [_prose(" ".join(table.doc.split("\n\n")[0].split())), ""]
        lines += ["| key | type | default | unit | meaning |", "|---|---|---|---|---|"]
        for k in table.keys:
            lines.append(
                f"| `{k.path}` | {_cell(k.type)} | {_cell(k.default)} | {_cell(k.unit)} | "
                f"{_cell(k.description)} |"
            )
        lines.append("")
    return lines


def _page(title: str, intro: list[str], all_tables: list[Table]) -> str:
    return "\n".join([f"# {title}", "", *intro, *render(all_tables)]) + "\n"


def experiment_file_reference() -> str:
    """Every key of an experiment file, from :class:`robustarm.config.schema.ExperimentConfig`."""
    from robustarm.config.schema import ExperimentConfig

    intro = [
        "Generated from the schema (`robustarm.config.schema`, the `[controller]` tables from "
        "the controller registry `robustarm.config.controllers`) each time the site is built. "
        "An experiment file is TOML; a key not listed here is refused with one line naming it "
        'and the keys expected. Numbers may be arithmetic in strings (`"pi/4 + 0.5"`, '
        '`"radians(30)"`: numbers, `+ - * / **`, parentheses, `pi`, `e`, `tau`, `sqrt`, '
        "`sin`, `cos`, `tan`, `exp`, `log`, `radians`; nothing is `eval`-ed). Any key can be "
        "changed from the command line: `--set controller.rho.rate=15`.",
        "",
        "A table whose `type` key picks its kind (the trajectory, the controller, ρ, the PD+ "
        "gains) has one section per kind. `(n,)` is one value per joint; a gain written as a "
        "list is a diagonal. The bundled experiments are in `src/robustarm/experiments/`; "
        "`robustarm run NAME --out DIR` writes the resolved file, every key filled in, as "
        "`DIR/config.toml`.",
        "",
    ]
    return _page("Experiment file reference", intro, tables(ExperimentConfig))


# The campaign file's raw tables, read by robustarm.workflows.campaign.schema (not dataclasses):
# described here, and checked against the schema's own list so a new one cannot go unlisted.
_RAW = {
    "set": "every run: KEY = VALUE overrides, as `--set KEY=VALUE` does (nested tables are "
    "read leaf by leaf, merged)",
    "replace": "every run: KEY = TABLE, replacing the experiment's whole table at KEY (e.g. "
    "switching a controller's type)",
    "grid": "axes swept as a Cartesian product, KEY = [values] (a distribution's fields too, "
    "`distributions.NAME.FIELD`), and `[grid.variants.NAME]` tables",
}
_VARIANT = {
    "base": "the variant's own base experiment (default: the campaign's)",
    "set": "the variant's KEY = VALUE overrides (after the campaign's)",
    "replace": "the variant's KEY = TABLE replacements (after the campaign's)",
    "grid": "axes of this variant only",
}


def campaign_file_reference() -> str:
    """Every key of a campaign file, from :mod:`robustarm.workflows.campaign.schema`."""
    from robustarm.workflows.campaign import schema

    if set(_RAW) != set(schema._RAW_KEYS) or set(_VARIANT) != set(schema._VARIANT_KEYS):
        raise RuntimeError("the campaign schema's raw tables changed: describe them here")
    top = tables(schema._Settings)
    raw = Table(
        "",
        "The top level: overrides and the grid",
        "",
        tuple(Key(name, "a table", "none", "", text) for name, text in _RAW.items()),
    )
    variant = Table(
        "grid.variants.NAME",
        "grid.variants.NAME",
        "A named variant of the base experiment: one more grid axis, in file order.",
        tuple(
            Key(
                f"grid.variants.NAME.{name}",
                "a string" if name == "base" else "a table",
                "none",
                "",
                text,
            )
            for name, text in _VARIANT.items()
        ),
    )
    intro = [
        "Generated from the campaign schema (`robustarm.workflows.campaign.schema`, "
        "`.resolved`, `.distributions`) each time the site is built. A campaign file is TOML: "
        "a base experiment, distributions over plant parameters, a grid and the samples per "
        "grid point; every run is a full experiment ([Experiment file](experiment-file.md)), so "
        "any experiment key can be set, replaced or swept. How to run one: "
        "[A campaign on a Dask cluster](../howto/dask.md).",
        "",
    ]
    # The schema module's docstring: an annotated example file, then how overrides, grid points
    # and the draws combine.
    doc = inspect.cleandoc(schema.__doc__ or "")
    example, rules = doc.split("Top-level keys::", 1)[1].split("Overrides, in the order", 1)
    intro += [
        "An annotated example:",
        "",
        "```toml",
        textwrap.dedent(example).strip("\n"),
        "```",
        "",
    ]
    for paragraph in ("Overrides, in the order" + rules).split("\n\n"):
        intro += [" ".join(paragraph.replace("``", "`").split()), ""]
    return _page("Campaign file reference", intro, [*top, raw, variant])
