"""One dispatch style: every subcommand of the parser has a handler and a line in the docs."""

from __future__ import annotations

import argparse

import robustarm.cli as cli


def _subcommands() -> dict[str, argparse.ArgumentParser]:
    parser = cli.build_parser()
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_every_command_has_a_handler_and_is_listed_in_the_module_docstring() -> None:
    commands = _subcommands()
    assert {"run", "reproduce", "info", "compare", "campaign", "bench"} <= set(commands)
    for name, parser in commands.items():
        assert callable(parser.get_default("handler")), name
        assert f"``{name}``" in (cli.__doc__ or ""), name
