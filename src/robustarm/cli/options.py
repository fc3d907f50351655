"""Command-line options shared by several sub-commands."""

from __future__ import annotations

import argparse

# A command stopped by Ctrl-C, after saying what it kept (the shell's 128 + SIGINT).
EXIT_INTERRUPTED = 130


def add_set_option(parser: argparse.ArgumentParser, what: str) -> None:
    """``--set KEY=VALUE`` (repeatable) into ``args.overrides``; ``what`` completes its help."""
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help=f"override {what} (repeatable; VALUE is read as TOML, bare words as strings)",
    )


def add_force_option(parser: argparse.ArgumentParser) -> None:
    """``--force``: write even where a file robustarm did not write would be overwritten."""
    parser.add_argument(
        "--force",
        action="store_true",
        help="overwrite files robustarm did not write (by default they are kept, and a clash "
        "is refused)",
    )
