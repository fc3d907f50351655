"""A design's score on a plant set: objective values, constraint violations and, for the
hold-out report, every metric's distribution over the plants."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.types import Array
from robustarm.workflows.tune.objective import METRICS, Constraint, Objective, plant_values
from robustarm.workflows.tune.plants import Evaluation

STATISTICS = ("mean", "p50", "p95", "max")


@dataclass(frozen=True)
class Score:
    """values : one per objective; violations : one per constraint (<= 0: met)."""

    values: list[float]
    violations: list[float]

    @property
    def feasible(self) -> bool:
        return all(v <= 0 for v in self.violations)


def score(
    evaluation: Evaluation, objectives: Sequence[Objective], constraints: Sequence[Constraint]
) -> Score:
    m, d = evaluation.metrics, evaluation.diverged
    return Score(
        values=[o.value(m, d) for o in objectives],
        violations=[c.violation(m, d) for c in constraints],
    )


def _finite(value: float) -> float | None:
    """JSON has no inf or NaN: a statistic that a divergence made infinite is null."""
    return value if math.isfinite(value) else None


def _stats(values: Array) -> dict[str, float | None]:
    v = np.asarray(values, dtype=float)
    return {
        "mean": _finite(float(np.mean(v))),
        "p50": _finite(float(np.quantile(v, 0.5, method="inverted_cdf"))),
        "p95": _finite(float(np.quantile(v, 0.95, method="inverted_cdf"))),
        "max": _finite(float(np.max(v))),
    }


def metric_stats(evaluation: Evaluation) -> dict[str, Any]:
    """Per metric the mean, p50, p95 and max over the plants of its worst-joint value (a
    diverged plant counts as +inf, so a statistic it reaches is null), and for per-joint
    metrics the same per joint (``per_joint``: statistic → (n,) list)."""
    out: dict[str, Any] = {}
    diverged = evaluation.diverged
    for name, (per_joint, unit) in METRICS.items():
        if name != "diverged" and name not in evaluation.metrics:
            continue
        entry: dict[str, Any] = {
            "unit": unit,
            **_stats(plant_values(evaluation.metrics, diverged, name)),
        }
        if per_joint:
            columns = np.asarray(evaluation.metrics[name], dtype=float)
            columns = np.where(diverged[:, None] | ~np.isfinite(columns), np.inf, columns)
            per = [_stats(columns[:, i]) for i in range(columns.shape[1])]
            entry["per_joint"] = {s: [p[s] for p in per] for s in STATISTICS}
        out[name] = entry
    return out


def holdout_report(
    evaluation: Evaluation, objectives: Sequence[Objective], constraints: Sequence[Constraint]
) -> dict[str, Any]:
    """What tuning.json says of a design on the hold-out plants."""
    s = score(evaluation, objectives, constraints)
    holds: list[dict[str, Any]] = []
    for c in constraints:
        values, bound = c.per_plant(evaluation.metrics, evaluation.diverged)
        holds.append(
            {
                "constraint": c.statement(),
                "violation": _finite(min(s.violations[len(holds)], 1e300)),
                "met": bool(s.violations[len(holds)] <= 0),
                "plants_within": int(np.sum(values <= bound)),
            }
        )
    return {
        "size": int(evaluation.diverged.shape[0]),
        "value": [_finite(v) for v in s.values],
        "feasible": s.feasible,
        "diverged": int(np.sum(evaluation.diverged)),
        "constraints": holds,
        "metrics": metric_stats(evaluation),
    }
