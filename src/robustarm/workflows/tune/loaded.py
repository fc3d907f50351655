"""A tuning file resolved and checked: :class:`Tuning` and :func:`load_tuning`.

Everything that can be wrong with the file is found here, before anything is made or run: the
uncertainty campaign expanded and checked, the starting design and every parameter at both ends
of its range built.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError
from robustarm.workflows.campaign.grid import expand
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.tune import space
from robustarm.workflows.tune.plants import (
    HOLDOUT_OFFSET,
    PlantSet,
    build_all,
    coverage,
    design_configs,
)
from robustarm.workflows.tune.schema import TuningFile, read_tuning_file


@dataclass(frozen=True)
class Tuning:
    """A tuning file resolved: its campaign's point(s), the arm's joints, the starting design's
    values of the parameters (None where not expressible) and whether runs are compiled."""

    file: TuningFile
    campaign: Campaign
    joints: int
    start: dict[str, Any] | None
    compiled: bool

    def plants(self, *, holdout: bool = False, size: int | None = None) -> PlantSet:
        if holdout:
            return PlantSet(self.campaign, HOLDOUT_OFFSET, size or self.file.holdout)
        return PlantSet(self.campaign, 0, size or self.file.samples)

    def design(self, params: dict[str, Any] | None) -> list[tuple[str, Any]]:
        """The overrides of a design (None: the starting design, no overrides)."""
        if params is None:
            return []
        return space.overrides(
            self.file.parameters, params, self.joints, self.campaign.points[0].table
        )


def load_tuning(
    path: str | Path, overrides: Sequence[str] = (), *, scored_only: bool = False
) -> Tuning:
    """Read and check a tuning file; ConfigError says what is wrong and where (``scored_only``:
    a design scored as it is, no [[parameters]] needed)."""
    return check_tuning(read_tuning_file(path, tuple(overrides), scored_only=scored_only),
                        str(path))  # fmt: skip


def check_tuning(file: TuningFile, where: str) -> Tuning:
    """A tuning file read (:func:`~robustarm.workflows.tune.schema.parse_tuning`), resolved and
    checked: its campaign expanded, the start and every parameter at both ends of its range
    built; ConfigError names ``where``."""
    try:
        campaign = expand(file.campaign)
        one = PlantSet(campaign, 0, 1)
        start_runs = build_all(design_configs(one, []))
        joints = start_runs[0].plant.n
        for end, design in zip(("low", "high"), space.ends(file.parameters, joints), strict=True):
            try:
                design_overrides = space.overrides(
                    file.parameters, design, joints, campaign.points[0].table
                )
                build_all(design_configs(one, design_overrides))
            except ConfigError as exc:
                raise ConfigError(
                    f"parameters: every parameter at the {end} end of its range gives an invalid "
                    f"experiment ({exc}); narrow the ranges"
                ) from None
        metrics = {o.metric for o in file.objectives} | {c.metric for c in file.constraints}
        if "rho_final" in metrics and start_runs[0].config.controller.type != "robust":
            raise ConfigError("metric 'rho_final': only the robust law has a ρ")
        for c in file.constraints:
            if isinstance(c.max, tuple) and len(c.max) != joints:
                raise ConfigError(
                    f"constraints.max = {list(c.max)}: {len(c.max)} bounds for a {joints}-joint arm"
                )
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    start = space.start(file.parameters, campaign.points[0].table, joints)
    return Tuning(file, campaign, joints, start, coverage(start_runs[0]))
