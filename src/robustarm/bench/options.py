"""The suite's command-line options, apart from the suite so that building the ``robustarm``
parser (``--help``) imports none of it."""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_OUT = Path("bench-results")  # relative: the current folder, never the installed package


def add_bench_arguments(parser: argparse.ArgumentParser) -> None:
    """``--quick``, ``--only CASE ...`` (checked by the runner) and ``--out DIR``."""
    parser.add_argument("--quick", action="store_true", help="short runs (well under a minute)")
    parser.add_argument(
        "--only",
        nargs="+",
        metavar="CASE",
        help="run these cases only (two_link, batch, scara, panda, trees, startup, command, "
        "memory, controllers, peers, mujoco)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"folder for the JSON table (default: ./{DEFAULT_OUT})",
    )
