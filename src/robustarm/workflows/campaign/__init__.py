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
