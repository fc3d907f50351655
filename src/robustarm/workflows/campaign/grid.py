"""Expand a campaign file into its grid points: read the bases, apply overrides, check each point.

Every point is checked before anything runs (parsed and built with each distribution at its
middle, u = 0.5), so a typo in a variant fails in a second, not after an hour on a cluster.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError, load_table, overridden_text, parse_section, to_table
from robustarm.config.builders import build
from robustarm.experiments import bundled_experiments
from robustarm.resources import check_memory
from robustarm.workflows.campaign.distributions import Distribution
from robustarm.workflows.campaign.overrides import apply, format_value, toml_literal
from robustarm.workflows.campaign.resolved import Campaign, Cell, GridPoint
from robustarm.workflows.campaign.sampling import check_nominals, point_config
from robustarm.workflows.campaign.schema import CampaignFile, Variant, read_campaign_file

DISTRIBUTION_AXIS = "distributions."  # grid keys distributions.NAME.FIELD sweep a distribution


def resolve_base(base: str, folder: Path) -> Path:
    """An experiment file relative to the campaign's folder, else a bundled experiment."""
    path = folder / base
    if path.is_file():
        return path
    bundled = bundled_experiments()
    name = Path(base).stem if base.endswith(".toml") else base
    if name in bundled and "/" not in base:
        return bundled[name]
    raise ConfigError(
        f"base = {base!r}: no such experiment file (looked in {folder}) and not a bundled "
        f"experiment ({', '.join(bundled)})"
    )


def _set_field(dists: list[Distribution], key: str, value: Any, where: str) -> None:
    """Apply a grid value ``distributions.NAME.FIELD`` to every distribution named NAME."""
    parts = key.split(".")
    names = list(dict.fromkeys(d.label for d in dists))
    if len(parts) != 3 or parts[1] not in names:
        raise ConfigError(
            f"{where}: expected distributions.NAME.FIELD with NAME one of "
            + (", ".join(map(repr, names)) or "(no distributions)")
        )
    for i, dist in enumerate(dists):
        if dist.label != parts[1]:
            continue
        fields = [f.name for f in dataclasses.fields(dist) if f.name not in ("type", "target")]
        if parts[2] not in fields or parts[2] == "name":
            raise ConfigError(f"{where}: a {dist.type} distribution has no field {parts[2]!r}")
        dists[i] = parse_section(type(dist), {**to_table(dist), parts[2]: value}, where)


def _cells(axes: list[str], file: CampaignFile) -> dict[str, bool]:
    """Axis key → whether every value on it is a number (else the column holds TOML text)."""
    values: dict[str, list[Any]] = {key: [] for key in axes}
    for key, vals in (*file.axes, *(a for v in file.variants for a in v.axes)):
        values[key].extend(vals)
    return {
        key: all(isinstance(v, int | float) and not isinstance(v, bool) for v in vals)
        for key, vals in values.items()
    }


def _label(variant: str, values: tuple[tuple[str, Any], ...], axes: list[str]) -> str:
    short = [key.rsplit(".", 1)[-1] for key in axes]
    names = {key: s if short.count(s) == 1 else key for key, s in zip(axes, short, strict=True)}
    parts = [variant] if variant else []
    parts += [f"{names[key]}={format_value(value)}" for key, value in values]
    return ", ".join(parts) or "base"


def _variant_table(file: CampaignFile, variant: Variant) -> dict[str, Any]:
    where = f"grid.variants.{variant.name}" if variant.name else ""
    base = variant.base or file.base
    try:
        path = resolve_base(base, file.folder)
        table = load_table(path)
    except ConfigError as exc:
        raise ConfigError(f"{where + '.' if variant.base else ''}{exc}") from None
    _absolute_urdf(table, path.parent)
    steps = (
        ("replace", file.replacements),
        ("set", file.overrides),
        (f"{where}.replace", variant.replacements),
        (f"{where}.set", variant.overrides),
    )
    for name, pairs in steps:
        for key, value in pairs:
            apply(table, key, value, f"{name}.{key}")
    _absolute_urdf(table, file.folder)  # a URDF named by the campaign's own overrides
    return table


def _absolute_urdf(table: dict[str, Any], folder: Path) -> None:
    """A relative plant.urdf or model.file made absolute against the file that named it (as
    :func:`robustarm.config.load_experiment` does), so workers elsewhere find it."""
    for section, key in (("plant", "urdf"), ("model", "file")):
        node = table.get(section)
        value = node.get(key) if isinstance(node, dict) else None
        if isinstance(value, str) and not Path(value).is_absolute():
            node[key] = str((folder / value).resolve())  # type: ignore[index]


def expand(file: CampaignFile, *, source: str = "") -> Campaign:
    """The campaign's grid points, each checked to parse and build."""
    variants = file.variants or (Variant(name=""),)
    axes: list[str] = [key for key, _ in file.axes]
    for variant in variants:
        for key, _ in variant.axes:
            if key in dict(file.axes):
                raise ConfigError(
                    f"grid.variants.{variant.name}.grid.{key}: already an axis of [grid]"
                )
            if key not in axes:
                axes.append(key)
    targets = {d.target for d in file.distributions}
    for key in axes:
        if key in targets:
            raise ConfigError(f"grid.{key}: is also sampled by a distribution; choose one")
    numeric = _cells(axes, file)
    points: list[GridPoint] = []
    joints = 0
    for variant in variants:
        base_table = _variant_table(file, variant)
        var_axes = (*file.axes, *variant.axes)
        keys = [key for key, _ in var_axes]
        for combo in itertools.product(*(vals for _, vals in var_axes)):
            table = copy.deepcopy(base_table)
            dists = list(file.distributions)
            for key, value in zip(keys, combo, strict=True):
                where = f"grid.{key} = {toml_literal(value)}"
                if key.startswith(DISTRIBUTION_AXIS):
                    _set_field(dists, key, value, where)
                else:
                    apply(table, key, value, where)
            values = tuple(zip(keys, combo, strict=True))
            given = dict(values)
            columns: list[tuple[str, Cell]] = []
            for key in axes:
                cell: Cell = None
                if key in given:
                    cell = float(given[key]) if numeric[key] else toml_literal(given[key])
                columns.append((key, cell))
            point = GridPoint(
                index=len(points),
                variant=variant.name,
                label=_label(variant.name, values, axes),
                values=values,
                columns=tuple(columns),
                table=table,
                distributions=tuple(dists),
            )
            joints = max(joints, _check(point, file))
            points.append(point)
    _check_table_memory(len(points) * file.samples, joints, len(axes) + len(targets))
    return Campaign(
        **file.settings(),
        axes=tuple(axes),
        points=tuple(points),
        source=source,
    )


# A results row: ids, grid and sampled values, then per joint the metrics of
# robustarm.metrics (8 a joint) and a few scalars; Arrow and the summary's NumPy copies hold
# about twice the 8 bytes of each cell.
ROW_CELLS = (6, 8)  # (fixed cells, cells per joint)
BYTES_PER_CELL = 16


def _check_table_memory(n_runs: int, joints: int, columns: int) -> None:
    cells = ROW_CELLS[0] + columns + ROW_CELLS[1] * joints
    try:
        check_memory(
            f"the results table of {n_runs:,} runs",
            float(n_runs) * cells * BYTES_PER_CELL,
            "lower samples or the grid (or split the campaign into several)",
        )
    except ValueError as exc:
        raise ConfigError(str(exc)) from None


# The extreme variates a draw can take (sampling keeps u inside [margin, 1 − margin]).
EDGES = (0.0, 1.0 - 1e-15)
MAX_CORNERS = 64  # up to 6 distributions: every combination of their ends is built


def _check(point: GridPoint, file: CampaignFile) -> int:
    """ConfigError unless the point's experiment is valid at the middle of every distribution,
    at each end of each one (the others at their middle) and, for up to 6 distributions, at
    every corner (each at one of its ends): a draw that makes a parameter invalid — a negative
    mass from an untruncated normal, ρ_max below a sampled ρ0 — is refused when the file is
    read, not discovered by a worker halfway through the campaign."""
    where = f"grid point {point.index} ({point.label})"
    check_nominals(point, where)
    middle = [0.5] * len(point.distributions)
    _, config = point_config(point, file.controller_model, middle, where)
    try:
        joints = build(config).plant.n
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    for i, dist in enumerate(point.distributions):
        for edge in EDGES:
            u = [*middle[:i], edge, *middle[i + 1 :]]
            sampled, config = point_config(point, file.controller_model, u, where)
            try:
                build(config)
            except ConfigError as exc:
                raise ConfigError(
                    f"{where}: distribution on {dist.target}: its draws reach "
                    f"{sampled[i][1]:.6g}, where the experiment is invalid ({exc}); narrow the "
                    "range, or bound a normal distribution with low/high"
                ) from None
    # Then the corners, where a constraint between two parameters (rho_max >= rho0) can fail
    # although each range is valid alone; past MAX_CORNERS only the ends above are checked.
    if len(middle) >= 2 and 2 ** len(middle) <= MAX_CORNERS:
        for corner in itertools.product(EDGES, repeat=len(middle)):
            sampled, config = point_config(point, file.controller_model, list(corner), where)
            try:
                build(config)
            except ConfigError as exc:
                values = ", ".join(f"{target} = {value:.6g}" for target, value in sampled)
                raise ConfigError(
                    f"{where}: the draws can reach {values} together, where the experiment "
                    f"is invalid ({exc}); narrow the ranges"
                ) from None
    return joints


def load_campaign(path: str | Path, overrides: Sequence[str] = ()) -> Campaign:
    """Read, expand and check a campaign file; ConfigError says what is wrong and where.

    overrides : ``--set KEY=VALUE`` assignments, applied to the file's table; they are kept
    with the file's text in the campaign folder (campaign.toml) so the folder says how it was
    made.
    """
    path = Path(path)
    file = read_campaign_file(path, overrides)
    source = overridden_text(path.read_text(encoding="utf-8-sig"), tuple(overrides))
    try:
        return expand(file, source=source)
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
