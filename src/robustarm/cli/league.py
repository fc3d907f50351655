"""``robustarm league FILE --out DIR``: every entry tuned on the same plants with the same
budget, scored on the same hold-out plants; the leaderboard.

Registered by :mod:`robustarm.cli` through :func:`register`; the work is in
:mod:`robustarm.workflows.league`. Bad input raises ConfigError (one line, exit 2, before DIR is
made).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from robustarm.cli.options import EXIT_INTERRUPTED, add_set_option
from robustarm.config import ConfigError

_DESCRIPTION = """\
Compare robust laws on equal terms: every entry of the league file (a controller family with its
tuning space, or a fixed design) is tuned by robustarm tune over the same tuning plants with the
same number of trials, under the same conditions, then scored on the same hold-out plants.

  robustarm league FILE --out DIR [--resume] [--threads N] [--cluster A] [--set K=V]

DIR gets leaderboard.md, leaderboard.html and league.json (the entries ranked: constraints met
first, then by the objective on the hold-out plants), holdout.parquet (every entry × hold-out
plant), distributions.png, pareto.png (error against effort and chattering), and per entry
entries/NAME/: its tuning file, its study (tune/), design.toml (robustarm run it) and c/ (its
exported controller). A stopped league resumes with --resume: finished entries are kept, the
entry it was in starts again, and the leaderboard is the one an uninterrupted run writes. The
file format: python -m pydoc robustarm.workflows.league.schema."""


def register(subparsers: Any) -> None:
    """Add ``league`` to the ``robustarm`` sub-command parsers."""
    from robustarm.workflows.league.shipped import shipped_leagues

    parser = subparsers.add_parser(
        "league",
        help="tune every robust law on the same plants and budget; rank them (a leaderboard)",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "file",
        metavar="FILE",
        help="a league TOML file or the name of a shipped one "
        f"({', '.join(shipped_leagues()) or 'none'})",
    )
    parser.add_argument("--out", type=Path, metavar="DIR", required=True, help="the folder")
    parser.add_argument(
        "--resume",
        action="store_true",
        help="finish the league in DIR (refused if it was made from another file)",
    )
    parser.add_argument(
        "--threads", type=int, metavar="N", help="threads a batch (default: every core)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar or leaderboard")
    parser.add_argument(
        "--cluster",
        metavar="ADDRESS",
        help="a Dask scheduler whose workers score the trials (the study stays "
        "in DIR; not repeatable trial for trial)",
    )
    add_set_option(parser, "a key of the league file, e.g. --set trials=20")
    parser.set_defaults(handler=cmd_league)


def cmd_league(args: argparse.Namespace) -> int:
    from robustarm.workflows.league import league, load_league, resolve_league

    if args.threads is not None and args.threads < 1:
        raise ConfigError(f"--threads {args.threads}: expected an integer >= 1")
    loaded = load_league(resolve_league(args.file), tuple(args.overrides))
    try:
        outcome = league(loaded, args.out, resume=args.resume, threads=args.threads,
                         quiet=args.quiet, cluster=args.cluster)  # fmt: skip
    except KeyboardInterrupt:
        print(f"robustarm league: interrupted; rerun with --resume to finish {args.out} (the "
              "entry it was in starts again)", file=sys.stderr)  # fmt: skip
        return EXIT_INTERRUPTED
    print(f"wrote {outcome.folder}/leaderboard.md ({outcome.entries_run} entries run here; "
          f"winner: {outcome.board['winner']})")  # fmt: skip
    return 0
