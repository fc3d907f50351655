"""Robustness campaigns: Monte Carlo over uncertain plant parameters and sweeps over any
experiment field, on every local core or a Dask cluster, resumable, with summary plots.

::

    from robustarm.workflows.campaign import load_campaign, run_campaign, summary

    campaign = load_campaign("my_campaign.toml")     # checked: every grid point builds
    outcome = run_campaign(campaign, Path("out/c"))  # all local cores; resume=True continues
    summary(outcome.folder)                          # table per grid point + plots

The file format is in :mod:`robustarm.workflows.campaign.schema`; one row per run lands in
``out/c/results.parquet``. The same file and seed give the identical table whatever the
executor, the number of workers or the chunk size.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.lazy import lazy_face

if TYPE_CHECKING:
    from robustarm.workflows.campaign.distributions import (
        Distribution,
        NormalDistribution,
        RelativeDistribution,
        UniformDistribution,
    )
    from robustarm.workflows.campaign.executors import DaskExecutor, Executor, LocalExecutor
    from robustarm.workflows.campaign.grid import expand, load_campaign
    from robustarm.workflows.campaign.resolved import Campaign, CampaignSettings, GridPoint
    from robustarm.workflows.campaign.runner import CampaignOutcome, ChunkFailure, run_campaign
    from robustarm.workflows.campaign.sampling import RunSpec, run_spec, sample_seed
    from robustarm.workflows.campaign.schema import (
        CampaignFile,
        Variant,
        parse_campaign,
        read_campaign_file,
    )
    from robustarm.workflows.campaign.shipped import resolve_campaign, shipped_campaigns
    from robustarm.workflows.campaign.storage import read_campaign, read_results
    from robustarm.workflows.campaign.summary import CampaignSummary, PointStats, summarize, summary
    from robustarm.workflows.campaign.worker import run_chunk, simulate_chunk

# Each public name and the module that defines it; the modules load on first use.
_HOMES: dict[str, str] = {
    "Distribution": "robustarm.workflows.campaign.distributions",
    "NormalDistribution": "robustarm.workflows.campaign.distributions",
    "RelativeDistribution": "robustarm.workflows.campaign.distributions",
    "UniformDistribution": "robustarm.workflows.campaign.distributions",
    "DaskExecutor": "robustarm.workflows.campaign.executors",
    "Executor": "robustarm.workflows.campaign.executors",
    "LocalExecutor": "robustarm.workflows.campaign.executors",
    "expand": "robustarm.workflows.campaign.grid",
    "load_campaign": "robustarm.workflows.campaign.grid",
    "Campaign": "robustarm.workflows.campaign.resolved",
    "CampaignSettings": "robustarm.workflows.campaign.resolved",
    "GridPoint": "robustarm.workflows.campaign.resolved",
    "CampaignOutcome": "robustarm.workflows.campaign.runner",
    "ChunkFailure": "robustarm.workflows.campaign.runner",
    "run_campaign": "robustarm.workflows.campaign.runner",
    "RunSpec": "robustarm.workflows.campaign.sampling",
    "run_spec": "robustarm.workflows.campaign.sampling",
    "sample_seed": "robustarm.workflows.campaign.sampling",
    "CampaignFile": "robustarm.workflows.campaign.schema",
    "Variant": "robustarm.workflows.campaign.schema",
    "parse_campaign": "robustarm.workflows.campaign.schema",
    "read_campaign_file": "robustarm.workflows.campaign.schema",
    "resolve_campaign": "robustarm.workflows.campaign.shipped",
    "shipped_campaigns": "robustarm.workflows.campaign.shipped",
    "read_campaign": "robustarm.workflows.campaign.storage",
    "read_results": "robustarm.workflows.campaign.storage",
    "CampaignSummary": "robustarm.workflows.campaign.summary",
    "PointStats": "robustarm.workflows.campaign.summary",
    "summarize": "robustarm.workflows.campaign.summary",
    "summary": "robustarm.workflows.campaign.summary",
    "run_chunk": "robustarm.workflows.campaign.worker",
    "simulate_chunk": "robustarm.workflows.campaign.worker",
}

__all__ = [
    "Campaign",
    "CampaignFile",
    "CampaignOutcome",
    "CampaignSettings",
    "CampaignSummary",
    "ChunkFailure",
    "DaskExecutor",
    "Distribution",
    "Executor",
    "GridPoint",
    "LocalExecutor",
    "NormalDistribution",
    "PointStats",
    "RelativeDistribution",
    "RunSpec",
    "UniformDistribution",
    "Variant",
    "expand",
    "load_campaign",
    "parse_campaign",
    "read_campaign",
    "read_campaign_file",
    "read_results",
    "resolve_campaign",
    "run_campaign",
    "run_chunk",
    "run_spec",
    "sample_seed",
    "shipped_campaigns",
    "simulate_chunk",
    "summarize",
    "summary",
]


lazy_face(__name__, _HOMES)
