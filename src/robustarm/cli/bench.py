"""``robustarm bench [--quick] [--only CASE ...] [--out DIR]``: the suite of
:mod:`robustarm.bench`, shipped with the package, so an installed robustarm can run it."""

from __future__ import annotations

import argparse
from typing import Any

from robustarm.bench.options import add_bench_arguments


def register(subparsers: Any) -> None:
    """Register ``bench`` on the CLI's subparsers (the suite itself loads when it runs)."""
    parser = subparsers.add_parser(
        "bench",
        help="run the benchmark suite (a Markdown table; JSON in ./bench-results/)",
        description="Time robustarm's engines beside hand-written baselines and peers, print a "
        "Markdown table and write it as JSON into --out. No time is asserted.",
    )
    add_bench_arguments(parser)
    parser.set_defaults(handler=_run_bench)


def _run_bench(args: argparse.Namespace) -> int:
    from robustarm.bench.run import run

    return int(run(quick=args.quick, only=args.only, out=args.out))  # ConfigError: bad --only
