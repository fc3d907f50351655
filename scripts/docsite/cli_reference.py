"""The command-line reference, generated from ``robustarm.cli.build_parser()`` so it cannot drift.

Every sub-command (and a sub-command's own sub-commands, were one to have them) gets a section
with its description, usage line and a table of its arguments: the option strings, the metavar,
the default and the help text, all read from the argparse objects.
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Iterator


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _first_sentence(text: str) -> str:
    """Up to the first full stop that ends a sentence ("eq. 3.24" and "e.g." do not)."""
    paragraph = " ".join(text.strip().split("\n\n")[0].split())
    match = re.search(r"(?<!eq)(?<!e\.g)(?<!i\.e)\.\s+(?=[A-Z(])", paragraph)
    return paragraph[: match.start()] if match else paragraph.rstrip(".")


def _description(text: str) -> list[str]:
    """Paragraphs as prose; a paragraph with indented lines (a usage sketch) as a text block."""
    out: list[str] = []
    for paragraph in text.strip().split("\n\n"):
        if any(line.startswith("  ") for line in paragraph.splitlines()):
            out += ["```text", paragraph.rstrip(), "```", ""]
        else:
            out += [" ".join(paragraph.split()), ""]
    return out


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def commands(parser: argparse.ArgumentParser, prefix: str = "robustarm") -> list[str]:
    """Every command's full name, e.g. ``robustarm run``, in the parser's order."""
    out: list[str] = []
    for name, sub in _subcommands(parser):
        out.append(f"{prefix} {name}")
        out.extend(commands(sub, f"{prefix} {name}"))
    return out


def _argument_row(action: argparse.Action) -> str:
    names = (
        ", ".join(f"`{s}`" for s in action.option_strings) or f"`{action.metavar or action.dest}`"
    )
    metavar = action.metavar if action.option_strings and action.nargs != 0 else None
    if isinstance(metavar, tuple):
        metavar = " ".join(metavar)
    if action.option_strings and action.nargs != 0 and metavar is None:
        metavar = action.dest.upper()
    value = f"`{metavar}`" if metavar else ""
    if action.nargs in ("*", "+"):
        value += " …"
    default = action.default
    shown = (
        "" if default in (None, False, argparse.SUPPRESS) or action.nargs == 0 else f"`{default}`"
    )
    if action.choices is not None and not isinstance(action, argparse._SubParsersAction):
        choices = ", ".join(f"`{c}`" for c in action.choices)
        value = f"{value} (one of {choices})".strip()
    help_text = (action.help or "") if action.help != argparse.SUPPRESS else ""
    if help_text and "%(" in help_text:
        help_text = help_text % {**vars(action), "prog": "robustarm"}
    return f"| {names} | {value} | {shown} | {_escape(help_text)} |"


def _section(name: str, parser: argparse.ArgumentParser, level: int) -> list[str]:
    lines = [f"{'#' * level} `{name}`", ""]
    if parser.description:
        lines += _description(parser.description)
    usage = parser.format_usage().strip().removeprefix("usage: ")
    lines += ["```text", usage, "```", ""]
    rows = [
        _argument_row(a)
        for a in parser._actions
        if not isinstance(a, argparse._HelpAction | argparse._SubParsersAction)
    ]
    if rows:
        lines += ["| argument | value | default | meaning |", "|---|---|---|---|", *rows, ""]
    if parser.epilog:
        lines += ["```text", parser.epilog.strip(), "```", ""]
    for sub_name, sub in _subcommands(parser):
        lines += _section(f"{name} {sub_name}", sub, level + 1)
    return lines


def cli_reference(parser: argparse.ArgumentParser) -> str:
    """The page's Markdown."""
    lines = [
        "# Command-line reference",
        "",
        "Generated from the parsers (`robustarm.cli.build_parser()`) each time the site is "
        "built, so every command and option below is the one the installed `robustarm` "
        "accepts. Every command also has `--help`. Bad input gets one line naming what was "
        "wrong and what was expected, and exit status 2 ([Reliability](../reliability.md)).",
        "",
        "| command | what it does |",
        "|---|---|",
    ]
    for name, sub in _subcommands(parser):
        summary = _first_sentence(sub.description or "")
        lines.append(f"| [`robustarm {name}`](#robustarm-{name}) | {_escape(summary)} |")
    lines.append("")
    for name, sub in _subcommands(parser):
        lines += _section(f"robustarm {name}", sub, 2)
    return "\n".join(lines) + "\n"
