"""robustarm's benchmark suite: one runner, every case beside its baseline in the same run.

    robustarm bench [--quick] [--only CASE ...] [--out DIR]
    python -m robustarm.bench.run [--quick] [--only CASE ...] [--out DIR]

Prints a Markdown table (median and spread over repeats, the ratio to the case's baseline
measured in the same run, the issue's goal) and writes it to ``DIR/bench-*.json`` (default
``./bench-results/`` of the current folder; the repository keeps its record in
``benchmarks/results/``). Times are
wall clock (``perf_counter``); the per-tick controller costs are means over many calls. Peers
(MuJoCo) run where installed. No timing is asserted: the table is for people.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path

import numpy as np

from robustarm.bench.batch import bench_batch
from robustarm.bench.command import bench_command
from robustarm.bench.common import Row
from robustarm.bench.mujoco_plant import bench_mujoco
from robustarm.bench.options import add_bench_arguments
from robustarm.bench.peers import bench_peers
from robustarm.bench.per_tick import bench_controllers
from robustarm.bench.pinocchio import bench_panda, bench_trees
from robustarm.bench.processes import bench_memory, bench_startup
from robustarm.bench.single import bench_scara, bench_two_link
from robustarm.config import ConfigError

BENCHES: dict[str, Callable[[bool], list[Row]]] = {
    "two_link": bench_two_link,
    "batch": bench_batch,
    "scara": bench_scara,
    "panda": bench_panda,
    "trees": bench_trees,
    "startup": bench_startup,
    "command": bench_command,
    "memory": bench_memory,
    "controllers": bench_controllers,
    "peers": bench_peers,
    "mujoco": bench_mujoco,
}


def markdown(rows: list[Row]) -> str:
    lines = [
        "| target | case | median | spread | unit | ratio | to | goal | met |",
        "|---|---|---:|---|---|---:|---|---|---|",
    ]
    for r in rows:
        ratio = "" if r.ratio is None else f"{r.ratio:.3g} ({r.ratio_means})"
        met = "" if r.met is None else ("yes" if r.met else "**no**")
        lines.append(
            f"| {r.target} | {r.case} | {r.median:.4g} | {r.spread} | {r.unit} | {ratio} | "
            f"{r.baseline} | {r.goal} | {met} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    add_bench_arguments(parser)
    args = parser.parse_args(argv)
    return run(quick=args.quick, only=args.only, out=args.out)


def run(*, quick: bool, only: list[str] | None = None, out: Path | None = None) -> int:
    unknown = sorted(set(only or ()) - set(BENCHES))
    if unknown:
        raise ConfigError(f"unknown case {unknown[0]!r}: expected some of {', '.join(BENCHES)}")
    import importlib.util

    if importlib.util.find_spec("numba") is None:
        raise ConfigError(
            "the bench compares the compiled engine with hand-written numba loops, and numba is "
            "not installed: install the bench's extra, e.g. .venv/bin/pip install '.[bench]'"
        )
    rows: list[Row] = []
    for name, bench in BENCHES.items():
        if only and name not in only:
            continue
        if quick and name in ("peers",):
            continue
        start = time.perf_counter()
        try:
            rows += bench(quick)
        except Exception as error:  # a failing case is reported, the others still run
            rows.append(Row(name, f"failed: {type(error).__name__}: {error}", float("nan"), "", ""))
        print(f"<!-- {name}: {time.perf_counter() - start:.1f} s -->", file=sys.stderr)
    table = markdown(rows)
    print(table)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        path = out / f"bench-{'quick-' if quick else ''}{stamp}.json"
        info = {
            "quick": quick,
            "python": sys.version.split()[0],
            "machine": platform.machine(),
            "cpus": os.cpu_count(),
            "numpy": np.__version__,
            "rows": [asdict(r) for r in rows],
        }
        try:
            import numba

            info["numba"] = numba.__version__
        except ImportError:
            pass
        path.write_text(json.dumps(info, indent=1, default=float) + "\n", encoding="utf-8")
        print(f"\nwritten {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
