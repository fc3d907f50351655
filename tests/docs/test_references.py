"""The generated references are complete: every public name, command, option and file key.

The lists checked against are read here from the packages, the parser and the schema directly
(not from the generator's own walk), so a name the generator skipped fails. Nothing is built:
the pages' Markdown is what scripts/docsite/hooks.py hands to MkDocs.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import inspect
import pkgutil
import re
import sys
import types
import typing
from pathlib import Path
from typing import Any, Union

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

from docsite import hooks  # noqa: E402


@pytest.fixture(scope="module")
def pages() -> dict[str, str]:
    return hooks.generated_pages()


def _packages_with_all() -> list[types.ModuleType]:
    import robustarm

    found = [robustarm]
    for info in pkgutil.walk_packages(robustarm.__path__, "robustarm."):
        if info.ispkg:
            found.append(importlib.import_module(info.name))
    return [m for m in found if hasattr(m, "__all__")]


def test_every_public_name_is_in_the_api_reference(pages: dict[str, str]) -> None:
    packages = _packages_with_all()
    assert {"robustarm", "robustarm.control", "robustarm.models"} <= {p.__name__ for p in packages}
    every_page = "\n".join(v for k, v in pages.items() if k.startswith("reference/api/"))
    for package in packages:
        page = pages[f"reference/api/{package.__name__}.md"]
        for name in package.__all__:
            obj = getattr(package, name)
            home = f"{getattr(obj, '__module__', '')}.{getattr(obj, '__qualname__', name)}"
            listed = f"`{package.__name__}.{name}`" in page or f"::: {home}\n" in page
            assert listed, f"{package.__name__}.{name} is not on its API page"
            if f"[{home}]" in page:  # a link to where it is rendered: that page must render it
                assert f"::: {home}\n" in every_page, home


def test_rest_markup_becomes_markdown_code() -> None:
    from docsite.griffe_roles import markdown

    text = "see :func:`~robustarm.simulate.simulate`, :mod:`robustarm.lazy` and ``x = 1``"
    assert markdown(text) == "see `simulate`, `robustarm.lazy` and `x = 1`"


def test_every_rendered_name_exists(pages: dict[str, str]) -> None:
    """mkdocstrings would fail the strict build on a stale identifier; catch it here, cheaply."""
    targets = re.findall(r"^::: (\S+)$", "\n".join(pages.values()), flags=re.M)
    assert len(targets) > 50
    assert len(targets) == len(set(targets)), "an object rendered twice"
    for target in targets:
        module, _, name = target.rpartition(".")
        assert hasattr(importlib.import_module(module), name), target


def _commands(parser: argparse.ArgumentParser, prefix: str) -> list[tuple[str, Any]]:
    out = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out.append((f"{prefix} {name}", sub))
                out += _commands(sub, f"{prefix} {name}")
    return out


def test_every_command_and_option_is_in_the_cli_reference(pages: dict[str, str]) -> None:
    from robustarm.cli import build_parser

    page = pages["reference/cli.md"]
    commands = _commands(build_parser(), "robustarm")
    assert {"robustarm run", "robustarm campaign", "robustarm identify"} <= {c for c, _ in commands}
    for command, parser in commands:
        section = page.split(f"`{command}`\n", 1)
        assert len(section) == 2, f"{command} has no section"
        body = re.split(r"\n#{2,} `", section[1])[0]
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):  # every command has it; said once
                continue
            for option in action.option_strings:
                assert f"`{option}`" in body, f"{command} {option}"
            if not action.option_strings and action.help != argparse.SUPPRESS:
                assert f"`{action.metavar or action.dest}`" in body, f"{command} {action.dest}"


def test_a_command_registered_later_appears_by_itself() -> None:
    """A new command needs no edit of the reference to appear (as tune and export did)."""
    from docsite.cli_reference import cli_reference

    from robustarm.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    later = sub.add_parser("later", description="Tune a controller's gains. More text.")
    later.add_argument("--trials", type=int, default=20, help="how many")
    page = cli_reference(parser)
    assert "| [`robustarm later`](#robustarm-later) | Tune a controller's gains |" in page
    assert "| `--trials` | `TRIALS` | `20` | how many |" in page


def _dotted_keys(cls: type, prefix: str = "") -> set[str]:
    """Every key path of a schema dataclass, through tagged unions and arrays of tables."""
    out: set[str] = set()
    for f in dataclasses.fields(cls):
        path = f"{prefix}{f.name}"
        out.add(path)
        hint = typing.get_type_hints(cls)[f.name]
        members = (
            list(typing.get_args(hint))
            if typing.get_origin(hint) in (Union, types.UnionType)
            else [hint]
        )
        for member in members:
            if typing.get_origin(member) is tuple:
                member = typing.get_args(member)[0]
            for inner in typing.get_args(member) or (member,):
                if dataclasses.is_dataclass(inner):
                    out |= _dotted_keys(inner, f"{path}.")  # type: ignore[arg-type]
    return out


def test_every_experiment_key_is_in_the_file_reference(pages: dict[str, str]) -> None:
    from robustarm.config.schema import ExperimentConfig

    page = pages["reference/experiment-file.md"]
    keys = _dotted_keys(ExperimentConfig)
    assert {
        "controller.rho.rate",
        "plant.chain.joints.bodies.mass",
        "disturbance.step_time",
    } <= keys
    missing = sorted(k for k in keys if f"| `{k}` |" not in page)
    assert not missing, missing


def test_every_campaign_key_is_in_the_file_reference(pages: dict[str, str]) -> None:
    from robustarm.workflows.campaign import schema

    page = pages["reference/campaign-file.md"]
    keys = _dotted_keys(schema._Settings) | set(schema._RAW_KEYS)
    keys |= {f"grid.variants.NAME.{k}" for k in schema._VARIANT_KEYS}
    assert {"samples", "distributions.percent", "grid", "grid.variants.NAME.base"} <= keys
    missing = sorted(k for k in keys if f"| `{k}` |" not in page)
    assert not missing, missing


@pytest.mark.parametrize("page", ["reference/experiment-file.md", "reference/campaign-file.md"])
def test_every_key_says_what_it_is(pages: dict[str, str], page: str) -> None:
    """A key without a comment or docstring clause in the schema would show an empty meaning."""
    rows = [r for r in pages[page].splitlines() if r.startswith("| `")]
    assert rows
    for row in rows:
        key, kind, default, _unit, meaning = (c.strip() for c in row.strip("|").split(" | ", 4))
        if not key.endswith(".type`"):
            assert meaning.strip(" |"), f"{key}: no description in the schema"
        assert kind and default, row


def test_the_study_pages_show_figures_the_hook_draws() -> None:
    from robustarm.experiments import FIGURES

    assert set(hooks.FIGURES) <= set(FIGURES)
    named = set()
    for path in (ROOT / "docs").rglob("*.md"):
        named |= set(re.findall(r"\(((?:study/)?figures/(fig\d_\d+)\.png)\)", path.read_text()))
    drawn = {name for _, name in named}
    assert drawn, "no page shows a figure"
    assert drawn <= set(hooks.FIGURES), drawn - set(hooks.FIGURES)


def test_every_nav_page_exists_or_is_generated(pages: dict[str, str]) -> None:
    nav = re.findall(
        r":\s*([\w/.-]+\.md)\s*$|^\s*-\s*([\w/.-]+\.md)\s*$",
        (ROOT / "mkdocs.yml").read_text(),
        flags=re.M,
    )
    paths = {a or b for a, b in nav}
    assert "getting-started.md" in paths and "reference/cli.md" in paths
    generated = set(pages) | {"study/derive.md"}
    missing = sorted(p for p in paths if p not in generated and not (ROOT / "docs" / p).is_file())
    assert not missing, missing
    assert inspect.getsource(hooks).count("study/derive.md") >= 1
