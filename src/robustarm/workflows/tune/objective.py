"""Objectives and constraints over a set of plants, from the campaign's per-run metrics.

A trial's plants give, per metric, one value a plant (B,): a per-joint metric (B, n) is reduced
over the joints first (``joints = "max"``: the worst joint, ``"sum"``, ``"mean"``). A plant whose
run diverged counts as +inf in every metric (worse than any design that stays bounded), and
``diverged`` itself is 1 there, 0 elsewhere. An objective is a statistic of those values: the
mean, the median, the worst (``max``), ``min`` or a quantile ``pNN`` (no interpolation, as the
campaign's p95: the value of one plant). A constraint bounds a metric on ``every`` plant, or at
a quantile (``at = "p95"``: 95 % of the plants); ``max`` may be a list, one bound a joint, read
as max_i value_i / bound_i <= 1 (the drives' torque limits).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Literal

import numpy as np

from robustarm.config import ConfigError
from robustarm.types import Array

# The campaign's metrics (robustarm.metrics and the compiled batch's ρ_final) a design is judged
# on: name → (per joint?, unit).
METRICS: dict[str, tuple[bool, str]] = {
    "late_max_error": (True, "rad"),
    "late_rms_error": (True, "rad"),
    "max_error": (True, "rad"),
    "rms_error": (True, "rad"),
    "final_error": (True, "rad"),
    "max_torque": (True, "N·m"),
    "torque_total_variation": (True, "N·m"),
    "control_effort": (False, "N²·m²·s"),
    "settling_time": (False, "s"),
    "rho_final": (False, ""),
    "diverged": (False, ""),
}
_QUANTILE = re.compile(r"^p(\d{1,2}(\.\d+)?|100)$")
Joints = Literal["max", "sum", "mean"]
BIG = 1e300  # what Optuna is told in place of +inf (it takes finite constraint values only)


def _check_metric(metric: str, where: str) -> None:
    if metric not in METRICS:
        raise ConfigError(f"{where}.metric = {metric!r}: expected one of {', '.join(METRICS)}")


def _check_statistic(statistic: str, where: str) -> None:
    if statistic not in ("mean", "median", "max", "min") and not _QUANTILE.match(statistic):
        raise ConfigError(
            f"{where} = {statistic!r}: expected mean, median, max, min or a quantile pNN "
            "(p50, p95, p99.9)"
        )


def statistic_of(values: Array, statistic: str) -> float:
    """``statistic`` of the per-plant values (B,); +inf values take part as +inf."""
    v = np.asarray(values, dtype=float)
    if statistic == "mean":
        return float(np.mean(v))
    if statistic == "max":
        return float(np.max(v))
    if statistic == "min":
        return float(np.min(v))
    q = 0.5 if statistic == "median" else float(statistic[1:]) / 100
    return float(np.quantile(v, q, method="inverted_cdf"))


def plant_values(
    metrics: dict[str, Array], diverged: Array, metric: str, joints: Joints = "max"
) -> Array:
    """One value a plant (B,) of ``metric`` : reduced over joints, +inf where diverged."""
    if metric == "diverged":
        return np.asarray(diverged, dtype=float)
    if metric not in metrics:
        raise ConfigError(
            f"metric {metric!r}: this experiment's runs do not give it (rho_final is the robust "
            "law's)"
        )
    values = np.asarray(metrics[metric], dtype=float)
    if values.ndim == 2:
        if joints == "sum":
            values = np.sum(values, axis=1)
        elif joints == "mean":
            values = np.mean(values, axis=1)
        else:
            values = np.max(values, axis=1)
    bad = np.asarray(diverged, dtype=bool) | ~np.isfinite(values)
    if metric == "settling_time":  # NaN = never settled: as bad as a divergence
        bad = np.asarray(diverged, dtype=bool) | np.isnan(values)
    return np.where(bad, np.inf, values)


@dataclass(frozen=True)
class Objective:
    """A statistic of a metric over the plants, minimised (or maximised)."""

    metric: str = "late_max_error"
    statistic: str = "p95"
    joints: Joints = "max"
    direction: Literal["minimize", "maximize"] = "minimize"

    def __post_init__(self) -> None:
        _check_metric(self.metric, "objectives")
        _check_statistic(self.statistic, "objectives.statistic")

    def statement(self) -> str:
        joints = "" if not METRICS[self.metric][0] else f" ({self.joints} over joints)"
        return f"{self.direction} {self.statistic} of {self.metric}{joints} over the plants"

    def value(self, metrics: dict[str, Array], diverged: Array) -> float:
        values = plant_values(metrics, diverged, self.metric, self.joints)
        if self.direction == "maximize":  # a diverged plant is the worst here too
            values = np.where(np.isinf(values), -np.inf, values)
        return statistic_of(values, self.statistic)


@dataclass(frozen=True)
class Constraint:
    """metric <= max on every plant (``at = "every"``) or at a quantile (``at = "p95"``)."""

    metric: str
    max: float | tuple[float, ...]
    at: str = "every"
    joints: Joints = "max"

    def __post_init__(self) -> None:
        _check_metric(self.metric, "constraints")
        if self.at != "every":
            _check_statistic(self.at, "constraints.at")
        bounds = self.max if isinstance(self.max, tuple) else (self.max,)
        if not bounds or not all(math.isfinite(b) for b in bounds):
            raise ConfigError(f"constraints.max = {self.max!r}: expected finite bounds")
        if isinstance(self.max, tuple):
            if not METRICS[self.metric][0]:
                raise ConfigError(
                    f"constraints.max = {list(self.max)!r}: {self.metric} is one number a run; "
                    "expected one bound"
                )
            if min(self.max) <= 0:
                raise ConfigError(f"constraints.max = {list(self.max)!r}: expected bounds > 0")

    def statement(self) -> str:
        where = "on every plant" if self.at == "every" else f"at {self.at}"
        bound = list(self.max) if isinstance(self.max, tuple) else self.max
        return f"{self.metric} <= {bound} {where}"

    def per_plant(self, metrics: dict[str, Array], diverged: Array) -> tuple[Array, float]:
        """Each plant's value (B,) and the bound it is held to."""
        if not isinstance(self.max, tuple):
            return plant_values(metrics, diverged, self.metric, self.joints), float(self.max)
        values = np.asarray(metrics[self.metric], dtype=float)
        bounds = np.asarray(self.max, dtype=float)
        if values.shape[1] != bounds.shape[0]:
            raise ConfigError(
                f"constraints.max: {bounds.shape[0]} bounds for a {values.shape[1]}-joint arm"
            )
        ratio = np.max(values / bounds, axis=1)
        bad = np.asarray(diverged, dtype=bool) | ~np.isfinite(ratio)
        return np.where(bad, np.inf, ratio), 1.0

    def violation(self, metrics: dict[str, Array], diverged: Array) -> float:
        """<= 0 where the design meets the constraint: (value − bound), relative to the bound
        where it is not zero; BIG where a plant diverged."""
        values, bound = self.per_plant(metrics, diverged)
        value = float(np.max(values)) if self.at == "every" else statistic_of(values, self.at)
        excess = value - bound
        if bound != 0:
            excess /= abs(bound)
        return min(excess, BIG)
