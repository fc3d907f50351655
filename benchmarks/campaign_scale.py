"""The campaign scale check of issue #4: 10,000 two-link runs of 10 s, metrics only.

    python benchmarks/campaign_scale.py [--samples 1250] [--chunk-size 500] [--dask]

Runs the shipped campaign ``seed_uncertain_30pct`` (8 grid points) with ``samples`` per point
on the local default executor (one worker process per core) and, with ``--dask``, again on a
2-worker ``distributed.LocalCluster``; prints the wall time of each and whether the two tables
are identical. Not part of ``robustarm bench``: it takes about a minute per executor.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq

from robustarm.workflows.campaign import DaskExecutor, LocalExecutor, load_campaign, run_campaign
from robustarm.workflows.campaign.shipped import resolve_campaign
from robustarm.workflows.campaign.storage import TABLE


def _rows(folder: Path) -> list[dict[str, object]]:
    """The table's rows with NaN made comparable (pyarrow's equals says NaN != NaN)."""
    return [
        {k: "nan" if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()}
        for row in pq.read_table(folder / TABLE).to_pylist()
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=1250)
    parser.add_argument("--chunk-size", type=int, default=500)
    parser.add_argument("--dask", action="store_true", help="also run on a 2-worker LocalCluster")
    args = parser.parse_args()
    overrides = (f"samples={args.samples}", f"chunk_size={args.chunk_size}")
    campaign = load_campaign(resolve_campaign("seed_uncertain_30pct"), overrides)
    with tempfile.TemporaryDirectory() as tmp:
        local = Path(tmp) / "local"
        start = time.perf_counter()
        outcome = run_campaign(campaign, local, executor=LocalExecutor(), progress=False)
        wall = time.perf_counter() - start
        print(f"local default: {outcome.n_done} runs of 10 s in {wall:.1f} s")
        if args.dask:
            from distributed import LocalCluster

            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
                dask = Path(tmp) / "dask"
                start = time.perf_counter()
                run_campaign(
                    campaign, dask, executor=DaskExecutor(cluster.scheduler_address), progress=False
                )
                wall = time.perf_counter() - start
            same = _rows(local) == _rows(dask)
            print(f"LocalCluster (2 workers): {wall:.1f} s; identical table: {same}")


if __name__ == "__main__":
    main()
