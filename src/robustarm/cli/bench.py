"""``robustarm bench [--quick]``: run the benchmark suite of the source tree's benchmarks/."""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Any


def _runner_path() -> Path:
    # src layout: <root>/src/robustarm/bench_cli.py -> <root>/benchmarks/run.py
    return Path(__file__).resolve().parents[2] / "benchmarks" / "run.py"


def add_bench_command(subparsers: Any) -> None:
    """Register ``bench`` on the CLI's subparsers."""
    parser = subparsers.add_parser(
        "bench",
        help="run the benchmark suite (a Markdown table; JSON in benchmarks/results/)",
        description="Time robustarm's engines beside hand-written baselines and peers, print a "
        "Markdown table and write it as JSON under benchmarks/results/. No time is asserted.",
    )
    parser.add_argument("--quick", action="store_true", help="short runs (well under a minute)")
    parser.add_argument("--out", type=Path, default=None, help="folder for the JSON table")
    parser.set_defaults(handler=_run_bench)


def _run_bench(args: argparse.Namespace) -> int:
    path = _runner_path()
    if not path.exists():
        print(f"robustarm bench: no benchmark suite at {path} (it ships with the source tree)",
              file=sys.stderr)  # fmt: skip
        return 2
    root = str(path.parents[1])
    if root not in sys.path:
        sys.path.insert(0, root)
    module = importlib.import_module("benchmarks.run")
    out = args.out if args.out is not None else path.parent / "results"
    return int(module.run(quick=args.quick, out=out))
