"""Statistics of a finished (or partial) campaign per grid point, from its results table.

A run's *late error* is its worst joint's late-window RMS error, max_i late_rms_error_i [rad];
a diverged run's is +inf. A run *succeeds* if it did not diverge and its late error is within
the campaign's tolerance. Peak torque and chattering are over the runs that did not diverge.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import pyarrow as pa  # type: ignore[import-untyped]

from robustarm.config import ExperimentConfig, parse_experiment
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.sampling import nominal


@dataclass(frozen=True)
class PointStats:
    """One grid point's statistics over its stored runs; NaN where it has none.

    late errors [rad]: median, p95 (95th percentile, no interpolation), worst; success : the
    fraction of runs that succeed; peak_torque : max over runs and joints of max |u_i| [N·m];
    chattering : median over runs of Σ_i TV(u_i) = Σ_i Σ_k |u_i,k+1 − u_i,k| [N·m].
    """

    point: int
    label: str
    runs: int
    diverged: int
    median: float
    p95: float
    worst: float
    success: float
    peak_torque: float
    chattering: float


def _joint_columns(table: pa.Table, stem: str) -> list[str]:
    pattern = re.compile(rf"^{re.escape(stem)}_\d+$")
    return [name for name in table.column_names if pattern.match(name)]


def _matrix(table: pa.Table, stem: str) -> np.ndarray:
    """The per-joint columns ``stem_1 .. stem_n`` as (B, n) floats (NaN for nulls)."""
    columns = _joint_columns(table, stem)
    if not columns:
        return np.full((table.num_rows, 0), np.nan)
    return np.column_stack([column(table, name) for name in columns])


def column(table: pa.Table, name: str) -> np.ndarray:
    """A numeric column as floats (B,), nulls as NaN."""
    values = table.column(name).to_pylist()
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def late_errors(table: pa.Table) -> np.ndarray:
    """Each run's late error (B,) [rad]: max over joints; +inf where it diverged or is NaN."""
    errors = _matrix(table, "late_rms_error")
    worst = errors.max(axis=1) if errors.shape[1] else np.full(errors.shape[0], np.nan)
    diverged = np.array(table.column("diverged").to_pylist(), dtype=bool)
    return np.where(diverged | np.isnan(worst), np.inf, worst)


def point_stats(table: pa.Table, campaign: Campaign, tolerance: float) -> list[PointStats]:
    """The statistics of every grid point, in point order."""
    points = column(table, "point")
    errors = late_errors(table)
    diverged = ~np.isfinite(errors)
    torque = _matrix(table, "max_torque")
    tv = _matrix(table, "torque_total_variation")
    stats = []
    for p in campaign.points:
        mine = points == p.index
        e = np.sort(errors[mine])
        calm = mine & ~diverged
        n = int(mine.sum())
        stats.append(
            PointStats(
                point=p.index,
                label=p.label,
                runs=n,
                diverged=int(diverged[mine].sum()),
                median=float(np.median(e)) if n else np.nan,
                p95=float(np.quantile(e, 0.95, method="inverted_cdf")) if n else np.nan,
                worst=float(e[-1]) if n else np.nan,
                success=float(np.mean(e <= tolerance)) if n else np.nan,
                peak_torque=float(np.nanmax(torque[calm])) if calm.any() else np.nan,
                chattering=float(np.median(tv[calm].sum(axis=1))) if calm.any() else np.nan,
            )
        )
    return stats


def _fmt(value: float, spec: str) -> str:
    if np.isnan(value):
        return "—"
    if np.isinf(value):
        return "diverged"
    return format(value, spec)


def format_stats(stats: list[PointStats], tolerance: float) -> str:
    """A plain-text table, one line per grid point."""
    width = max([len(s.label) for s in stats] + [10])
    head = (
        f"{'grid point':{width}s} {'runs':>5s} {'div.':>5s} {'median e [rad]':>15s} "
        f"{'p95 e [rad]':>12s} {'worst e [rad]':>14s} {f'ok ≤{tolerance:g}':>10s} "
        f"{'peak |u| [N·m]':>15s} {'TV(u) [N·m]':>12s}"
    )
    lines = [head, "-" * len(head)]
    for s in stats:
        success = "—" if np.isnan(s.success) else f"{100 * s.success:.0f} %"
        lines.append(
            f"{s.label:{width}s} {s.runs:5d} {s.diverged:5d} {_fmt(s.median, '.3e'):>15s} "
            f"{_fmt(s.p95, '.3e'):>12s} {_fmt(s.worst, '.3e'):>14s} {success:>10s} "
            f"{_fmt(s.peak_torque, '.1f'):>15s} {_fmt(s.chattering, '.4g'):>12s}"
        )
    return "\n".join(lines)


@dataclass(frozen=True)
class Levels:
    """An uncertainty level per run, for success-rate-against-uncertainty plots: (B,)."""

    values: np.ndarray
    label: str


def run_levels(table: pa.Table, campaign: Campaign) -> Levels | None:
    """The sampled value itself for one distribution; for several, the largest relative
    deviation from the nominal, max_j |x_j / nominal_j − 1| [%]. None without distributions."""
    targets = campaign.targets
    if not targets:
        return None
    if len(targets) == 1:
        return Levels(column(table, targets[0]), f"{targets[0]} (sampled)")
    points = column(table, "point").astype(int)
    nominals = np.full((len(campaign.points), len(targets)), np.nan)
    for p in campaign.points:
        config: ExperimentConfig = parse_experiment(p.table)
        for j, target in enumerate(targets):
            value = nominal(config, target)
            nominals[p.index, j] = value if value else np.nan
    sampled = np.column_stack([column(table, t) for t in targets])
    deviation = np.abs(sampled / nominals[points] - 1) * 100
    if np.isnan(deviation).all():
        return None
    return Levels(np.nanmax(deviation, axis=1), "largest relative parameter error [%]")
