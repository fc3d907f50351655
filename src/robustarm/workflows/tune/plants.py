"""The set of plants a design is scored on, and one design's runs on them as compiled batches.

The plants are the campaign's: the uncertainty campaign resolved (:func:`~robustarm.workflows.
campaign.grid.expand`, which checks every distribution's ends and corners) into its point(s),
and sample j drawn from the campaign's seed sequence exactly as ``robustarm campaign`` draws
it (:func:`~robustarm.workflows.campaign.sampling.point_config`). The tuning sample is samples
0 .. S − 1, the same plants for every trial (common random numbers: two designs differ by their
design, not by their luck); the hold-out sample is H other samples, from HOLDOUT_OFFSET on, never
seen while tuning. A design is a list of overrides applied to every point's table before the
draws, so its experiment is the campaign's run with those fields changed.

The runs go through :func:`~robustarm.workflows.campaign.batching.chunk_metrics`: one compiled
batch where the law and models are in the compiled engine's coverage, the reference loop
otherwise (:func:`coverage` says which).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.config import ConfigError, ExperimentConfig, check_experiment
from robustarm.config.builders import Experiment, build
from robustarm.types import Array
from robustarm.workflows.campaign.batching import batch_key, chunk_metrics
from robustarm.workflows.campaign.overrides import apply
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.sampling import sample_config

Override = tuple[str, Any]
HOLDOUT_OFFSET = 1 << 40  # hold-out sample j is the campaign's sample HOLDOUT_OFFSET + j


@dataclass(frozen=True)
class PlantSet:
    """``size`` plants a point of ``campaign``: samples ``first .. first + size − 1``."""

    campaign: Campaign
    first: int
    size: int

    @property
    def n_plants(self) -> int:
        return len(self.campaign.points) * self.size


@dataclass(frozen=True)
class Evaluation:
    """A design's runs on a plant set: metrics name → (B, n) or (B,), diverged (B,)."""

    metrics: dict[str, Array]
    diverged: Array


def design_configs(plants: PlantSet, design: Sequence[Override]) -> list[ExperimentConfig]:
    """The experiment of every plant under ``design``; ConfigError names a bad override."""
    out = []
    for point in plants.campaign.points:
        table = copy.deepcopy(point.table)
        for key, value in design:
            apply(table, key, value, f"the design's {key}")
        designed = dataclasses.replace(point, table=table)
        for j in range(plants.first, plants.first + plants.size):
            out.append(sample_config(plants.campaign, designed, j, f"sample {j}")[2])
    return out


def build_all(configs: Sequence[ExperimentConfig]) -> list[Experiment]:
    """Every experiment built (checked first, as ``robustarm run`` checks a file)."""
    experiments = []
    for config in configs:
        try:
            check_experiment(config)
            experiments.append(build(config))
        except (ConfigError, ValueError) as exc:
            raise ConfigError(str(exc)) from None
    return experiments


def coverage(experiment: Experiment) -> bool:
    """Whether the experiment's runs go through the compiled engine (else the reference loop)."""
    return batch_key(experiment) is not None


def evaluate(plants: PlantSet, design: Sequence[Override], *, threads: int = 1) -> Evaluation:
    """Run ``design`` on every plant; ConfigError where the design is not a valid experiment."""
    experiments = build_all(design_configs(plants, design))
    rows = chunk_metrics(experiments, threads=threads)
    names = [k for k, v in rows[0].items() if isinstance(v, np.ndarray | float | int)]
    metrics = {
        k: np.array([np.asarray(r.get(k, np.nan), dtype=float) for r in rows])
        for k in names
        if k not in ("diverged", "t_final")
    }
    diverged = np.array([bool(r["diverged"]) for r in rows])
    return Evaluation(metrics=metrics, diverged=diverged)
