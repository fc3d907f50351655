"""``robustarm tune FILE --out DIR``: tune a design over an uncertainty set (Optuna).

Registered by :mod:`robustarm.cli` through :func:`register`. The handler only parses arguments;
the work is in :mod:`robustarm.workflows.tune`. Bad input raises ConfigError, which the main
command line turns into one line and exit status 2, before DIR is made.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from robustarm.cli.options import EXIT_INTERRUPTED, add_set_option
from robustarm.config import ConfigError

_DESCRIPTION = """\
Tune a design (gains, the rho law's options, any experiment field) so that it holds over a set
of uncertain plants: an Optuna study (TPE, CMA-ES, NSGA-II for Pareto fronts) whose trials each
run every plant of the tuning sample as one compiled batch; the best design is then re-evaluated
beside the starting design on a fresh, larger hold-out sample.

  robustarm tune FILE --out DIR [--resume] [--trials N] [--timeout S] [--threads N] [--cluster A]

DIR gets study.sqlite (the study: rerun with --resume to continue it after a stop, or start a
second process with --resume to work on the same study), tuning.json (the objective, trials,
best parameters, start and best on the tuning and hold-out plants), best.toml (the tuned
experiment, for robustarm run), summary.md and plots; robustarm report DIR shows them. The file
format is in robustarm.workflows.tune.schema (python -m pydoc robustarm.workflows.tune.schema)."""


def register(subparsers: Any) -> None:
    """Add ``tune`` to the ``robustarm`` sub-command parsers (argparse's subparsers)."""
    from robustarm.workflows.tune.shipped import shipped_tunings

    parser = subparsers.add_parser(
        "tune",
        help="tune a design over an uncertainty set (robust gains; Optuna study)",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "file",
        metavar="FILE",
        help="a tuning TOML file or the name of a shipped one "
        f"({', '.join(shipped_tunings()) or 'none'})",
    )
    parser.add_argument("--out", type=Path, metavar="DIR", required=True, help="the folder")
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue the study in DIR, or join it from another process (refused if DIR's "
        "study was made from another file)",
    )
    parser.add_argument("--trials", type=int, metavar="N", help="the budget (default: the file's)")
    parser.add_argument(
        "--timeout", type=float, metavar="S", help="stop starting trials after S seconds"
    )
    parser.add_argument(
        "--threads", type=int, metavar="N", help="threads a batch (default: every core)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    parser.add_argument(
        "--cluster",
        metavar="ADDRESS",
        help="a Dask scheduler (e.g. tcp://10.0.0.5:8786) whose workers score the trials, one "
        "per worker thread at a time; the study stays in DIR (not repeatable trial for trial)",
    )
    add_set_option(parser, "a key of the tuning file, e.g. --set samples=16")
    parser.set_defaults(handler=cmd_tune)


def cmd_tune(args: argparse.Namespace) -> int:
    from robustarm.workflows.tune import load_tuning, tune
    from robustarm.workflows.tune.shipped import resolve_tuning

    for flag in ("trials", "threads"):
        value = getattr(args, flag)
        if value is not None and value < 1:
            raise ConfigError(f"--{flag} {value}: expected an integer >= 1")
    if args.timeout is not None and not args.timeout > 0:
        raise ConfigError(f"--timeout {args.timeout}: expected a positive time [s]")
    tuning = load_tuning(resolve_tuning(args.file), tuple(args.overrides))
    try:
        outcome = tune(
            tuning,
            args.out,
            resume=args.resume,
            threads=args.threads,
            trials=args.trials,
            timeout=args.timeout,
            quiet=args.quiet,
            cluster=args.cluster,
        )
    except KeyboardInterrupt:
        print(
            f"robustarm tune: interrupted; the study is kept in {args.out}/study.sqlite — rerun "
            "with --resume to continue",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(f"wrote {outcome.folder}/tuning.json ({outcome.trials_run} trials run here)")
    return 0
