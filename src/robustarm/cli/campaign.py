"""``robustarm campaign FILE --out DIR`` and ``robustarm campaign summary DIR``.

Registered by :mod:`robustarm.cli` through :func:`register`. Handlers only parse arguments;
the work is in :mod:`robustarm.workflows.campaign`. Bad input raises ConfigError, which the
main command line turns into exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from robustarm.cli.options import EXIT_INTERRUPTED, add_set_option
from robustarm.config import ConfigError

EXIT_FAILED_CHUNKS = 1

_DESCRIPTION = """\
Run a robustness campaign (Monte Carlo over uncertain plant parameters and sweeps over any
experiment field) into DIR, on every local core, N local processes (--workers) or a Dask
cluster (--cluster), then print a table per grid point and write summary plots in DIR/summary.

  robustarm campaign FILE --out DIR [--resume] [--workers N | --cluster ADDRESS] [--csv]
  robustarm campaign summary DIR [--tolerance RAD]

Each finished chunk of runs is stored at once (DIR/parts), so an interrupted campaign loses
nothing: rerun the same command with --resume. The table is DIR/results.parquet (one row per
run). The file format is described in robustarm.workflows.campaign.schema (python -m pydoc
robustarm.workflows.campaign.schema)."""


def register(subparsers: Any) -> None:
    """Add ``campaign`` to the ``robustarm`` sub-command parsers (argparse's subparsers)."""
    from robustarm.workflows.campaign.shipped import shipped_campaigns

    parser = subparsers.add_parser(
        "campaign",
        help="run a robustness campaign (Monte Carlo + sweeps), or summarise one",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "file",
        metavar="FILE",
        help="a campaign TOML file or the name of a shipped campaign "
        f"({', '.join(shipped_campaigns()) or 'none'}); or the word 'summary' followed by DIR",
    )
    parser.add_argument(
        "folder", nargs="?", metavar="DIR", help="after 'summary': the campaign folder"
    )
    parser.add_argument("--out", type=Path, metavar="DIR", help="the campaign folder to write")
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue the campaign already in DIR (refused if DIR holds another campaign)",
    )
    parser.add_argument(
        "--workers", type=int, metavar="N", help="local worker processes (default: every core)"
    )
    parser.add_argument(
        "--cluster",
        metavar="ADDRESS",
        help="run on the Dask cluster whose scheduler is at ADDRESS (e.g. tcp://host:8786); "
        'needs pip install "dask[distributed]"',
    )
    add_set_option(parser, "a key of the campaign file, e.g. --set samples=1250")
    parser.set_defaults(handler=cmd_campaign)
    parser.add_argument("--csv", action="store_true", help="also write DIR/results.csv")
    parser.add_argument(
        "--tolerance",
        type=float,
        metavar="RAD",
        help="with 'summary': the late RMS error [rad] counted as success "
        "(default: the campaign's tolerance)",
    )


def _summary(args: argparse.Namespace) -> int:
    from robustarm.workflows.campaign.summary import summary

    if args.folder is None:
        raise ConfigError("campaign summary: expected the campaign folder, DIR")
    for flag in ("out", "workers", "cluster"):
        if getattr(args, flag) is not None:
            raise ConfigError(f"campaign summary: --{flag} does not apply")
    if args.overrides:
        raise ConfigError("campaign summary: --set applies to running a campaign")
    if args.tolerance is not None and not args.tolerance > 0:
        raise ConfigError(f"--tolerance {args.tolerance}: expected a positive angle [rad]")
    summary(Path(args.folder), tolerance=args.tolerance)
    return 0


def _run(args: argparse.Namespace) -> int:
    from robustarm.workflows.campaign.executors import DaskExecutor, Executor, LocalExecutor
    from robustarm.workflows.campaign.grid import load_campaign
    from robustarm.workflows.campaign.runner import run_campaign
    from robustarm.workflows.campaign.shipped import resolve_campaign
    from robustarm.workflows.campaign.summary import summary

    if args.folder is not None:
        raise ConfigError(f"campaign: unexpected {args.folder!r}; the folder is --out DIR")
    if args.out is None:
        raise ConfigError("campaign: --out DIR is required")
    if args.tolerance is not None:
        raise ConfigError("campaign: --tolerance applies to 'campaign summary DIR'")
    if args.cluster and args.workers is not None:
        raise ConfigError("campaign: --workers and --cluster exclude each other")
    campaign = load_campaign(resolve_campaign(args.file), tuple(args.overrides))
    executor: Executor = DaskExecutor(args.cluster) if args.cluster else LocalExecutor(args.workers)
    try:
        outcome = run_campaign(
            campaign, args.out, executor=executor, resume=args.resume, csv=args.csv
        )
    except KeyboardInterrupt:
        print(
            f"robustarm campaign: interrupted; finished chunks are kept in {args.out} — "
            "rerun with --resume to continue",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(f"wrote {outcome.table} ({outcome.n_done} of {outcome.n_runs} runs)")
    if outcome.n_done:
        summary(args.out)
    if outcome.failures:
        runs = sum(len(f.runs) for f in outcome.failures)
        print(
            f"robustarm campaign: {runs} runs in {len(outcome.failures)} chunks failed every "
            f"attempt (see {args.out}/failures.json); the first error:\n"
            f"{outcome.failures[0].error}\nrerun with --resume to retry them",
            file=sys.stderr,
        )
        return EXIT_FAILED_CHUNKS
    return 0


def cmd_campaign(args: argparse.Namespace) -> int:
    """The ``campaign`` command: ``summary DIR`` or a campaign FILE run into ``--out``."""
    return _summary(args) if args.file == "summary" else _run(args)
