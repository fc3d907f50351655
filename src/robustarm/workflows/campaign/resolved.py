"""A resolved campaign: every grid point's full experiment table, ready to sample and run.

This is what workers receive and what a campaign folder records (``campaign.json``, plain JSON,
never a pickle), so a folder can be resumed, summarised and its runs re-simulated without the
original campaign or base files. :meth:`Campaign.fingerprint` hashes everything that decides the
results, so resuming from a different campaign is refused.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from typing import Any, Literal

from robustarm.config import ConfigError, parse_section, to_table
from robustarm.workflows.campaign.distributions import Distribution

# The table's value for an axis: a number, a TOML literal for lists and tables, or None where
# the axis belongs to another variant.
Cell = float | str | None


@dataclass(frozen=True)
class GridPoint:
    """One point of the grid.

    values : (axis key, value) for the axes this point sets; columns : (axis key, cell) for
    every axis of the campaign, as they appear in the results table; table : the raw experiment
    table with every override but the sampled values applied; distributions : the campaign's,
    with any swept field set.
    """

    index: int
    variant: str
    label: str
    values: tuple[tuple[str, Any], ...]
    columns: tuple[tuple[str, Cell], ...]
    table: dict[str, Any]
    distributions: tuple[Distribution, ...]


@dataclass(frozen=True, kw_only=True)
class CampaignSettings:
    """What a campaign file sets besides its base, grid and distributions, defined once for the
    file as read (:class:`~robustarm.workflows.campaign.schema.CampaignFile`) and the resolved
    :class:`Campaign`. samples per grid point, seed of the draws, runs per chunk, tolerance
    [rad] of the late RMS error counted as success, and whether the controller's model takes the
    sampled values too ("sampled") or stays the base experiment's ("nominal")."""

    name: str = ""  # names the campaign's tables and plots (default: the file's stem)
    notes: str = ""  # free text
    samples: int = 1  # Monte Carlo samples per grid point
    seed: int = 0  # the campaign's seed (an integer >= 0); each run's derives from it
    chunk_size: int = 4  # runs per chunk: the unit of work, retry and storage
    tolerance: float = 0.01  # [rad] a run succeeds if max_i late RMS error_i <= this
    # "nominal": the controller's model keeps the unsampled values; "sampled": it follows
    controller_model: Literal["nominal", "sampled"] = "nominal"

    def __post_init__(self) -> None:
        for key in ("samples", "chunk_size"):
            if getattr(self, key) < 1:
                raise ConfigError(f"{key} = {getattr(self, key)!r}: expected an integer >= 1")
        if self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r}: expected an integer >= 0")
        if self.tolerance <= 0:
            raise ConfigError(f"tolerance = {self.tolerance!r}: expected a positive angle [rad]")

    def settings(self) -> dict[str, Any]:
        """These fields alone, to build another class that shares them."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(CampaignSettings)}


@dataclass(frozen=True, kw_only=True)
class Campaign(CampaignSettings):
    """A campaign ready to run: ``len(points) * samples`` runs; run ``i`` is sample
    ``i % samples`` of point ``i // samples``. source : the file's text."""

    axes: tuple[str, ...]
    points: tuple[GridPoint, ...]
    source: str = ""

    @property
    def n_runs(self) -> int:
        return len(self.points) * self.samples

    @property
    def targets(self) -> tuple[str, ...]:
        """The sampled keys, in the order of the file's distributions."""
        return tuple(d.target for d in self.points[0].distributions) if self.points else ()

    def results_part(self) -> dict[str, Any]:
        """Everything that decides the results table (not chunking, tolerance or notes)."""
        return {
            "samples": self.samples,
            "seed": self.seed,
            "controller_model": self.controller_model,
            "axes": list(self.axes),
            "points": [_point_json(p) for p in self.points],
        }

    def fingerprint(self) -> str:
        """SHA-256 of :meth:`results_part` as canonical JSON."""
        text = json.dumps(self.results_part(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "notes": self.notes,
            "chunk_size": self.chunk_size,
            "tolerance": self.tolerance,
            "source": self.source,
            **self.results_part(),
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Campaign:
        return cls(
            name=data["name"],
            notes=data["notes"],
            samples=int(data["samples"]),
            seed=int(data["seed"]),
            chunk_size=int(data["chunk_size"]),
            tolerance=float(data["tolerance"]),
            controller_model=data["controller_model"],
            axes=tuple(data["axes"]),
            points=tuple(_point_from_json(p) for p in data["points"]),
            source=data.get("source", ""),
        )


@dataclass(frozen=True)
class _Distributions:
    items: tuple[Distribution, ...] = ()


def _point_json(point: GridPoint) -> dict[str, Any]:
    return {
        "index": point.index,
        "variant": point.variant,
        "label": point.label,
        "values": [[k, v] for k, v in point.values],
        "columns": [[k, v] for k, v in point.columns],
        "table": point.table,
        "distributions": [to_table(d) for d in point.distributions],
    }


def _point_from_json(data: dict[str, Any]) -> GridPoint:
    dists: _Distributions = parse_section(_Distributions, {"items": data["distributions"]})
    return GridPoint(
        index=int(data["index"]),
        variant=data["variant"],
        label=data["label"],
        values=tuple((k, v) for k, v in data["values"]),
        columns=tuple((k, v) for k, v in data["columns"]),
        table=data["table"],
        distributions=dists.items,
    )
