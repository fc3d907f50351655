"""The work of one chunk, as a worker process (local or on a Dask cluster) does it.

:func:`simulate_chunk` is the one function that turns experiments into metric rows; it runs
the chunk's runs as compiled batches where it can (:mod:`robustarm.workflows.campaign.batching`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from robustarm.config import ExperimentConfig
from robustarm.config.builders import build
from robustarm.workflows.campaign.batching import chunk_metrics
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.sampling import RunSpec, run_spec

Row = dict[str, Any]  # one run: column name → a number, bool, string or None
Chunk = tuple[int, ...]  # run indices

ID_COLUMNS = ("run", "point", "sample", "seed", "variant")
LAST_COLUMNS = ("diverged", "message")


def flatten_metrics(metrics: dict[str, Any]) -> Row:
    """Result.metrics() as flat columns: per-joint arrays (n,) become ``key_1 .. key_n``."""
    row: Row = {}
    for key, value in metrics.items():
        if isinstance(value, np.ndarray) and value.ndim == 1:
            for i, v in enumerate(value.tolist()):
                row[f"{key}_{i + 1}"] = v
        elif isinstance(value, np.ndarray | np.generic):
            row[key] = value.item()
        else:
            row[key] = value
    return row


def simulate_chunk(configs: Sequence[ExperimentConfig]) -> list[Row]:
    """Simulate every experiment; one row of flattened :meth:`Result.metrics` per config, in
    order. A diverged run is a row with ``diverged = True`` and its message."""
    return [flatten_metrics(m) for m in chunk_metrics([build(config) for config in configs])]


def identity(spec: RunSpec) -> Row:
    """The columns that say which run a row is: ids, grid values, sampled values."""
    return {
        "run": spec.index,
        "point": spec.point.index,
        "sample": spec.sample,
        "seed": spec.seed,
        "variant": spec.point.variant,
        **dict(spec.point.columns),
        **dict(spec.sampled),
    }


def compile_loops(campaign: Campaign) -> int:
    """Compile, here and once, the compiled loops the campaign's workers will load: the first
    run of each variant, two samples long. Returns how many runs that took.

    Workers on this machine load the built loop from the user's cache; without this, each of N
    workers generated and compiled the same loop at the same time on a cold cache.
    """
    firsts: dict[str, int] = {}
    for point in campaign.points:
        firsts.setdefault(point.variant, point.index * campaign.samples)
    configs = []
    for index in firsts.values():
        config = run_spec(campaign, index).config
        sim = dataclasses.replace(config.simulation, t_final=2 * config.simulation.dt_control)
        configs.append(dataclasses.replace(config, simulation=sim))
    simulate_chunk(configs)
    return len(configs)


def run_chunk(campaign: Campaign, runs: Chunk) -> list[Row]:
    """The rows of the runs ``runs`` : ids and grid/sampled values, then the metrics."""
    specs = [run_spec(campaign, index) for index in runs]
    rows = simulate_chunk([spec.config for spec in specs])
    if len(rows) != len(specs):
        raise RuntimeError(f"simulate_chunk returned {len(rows)} rows for {len(specs)} runs")
    return [{**identity(spec), **row} for spec, row in zip(specs, rows, strict=True)]
