"""Campaign files: the typed schema and its reader (robustness campaigns: Monte Carlo + sweeps).

A campaign file is TOML. Every run of a campaign is a full, validated experiment: the ``base``
experiment's table with overrides applied, read by :func:`robustarm.config.parse_section`.

Top-level keys::

    name = "seed_uncertain_30pct"     # default: the file's stem
    notes = "..."
    base = "seed_adaptive_k1000"      # a bundled experiment, or a path to an experiment file
                                      # (relative paths resolve against the campaign's folder)
    samples = 4                       # Monte Carlo samples per grid point (default 1)
    seed = 2024                       # the campaign's seed (integer >= 0, default 0)
    chunk_size = 4                    # runs per chunk: the unit of work, retry and storage
    tolerance = 0.01                  # [rad] a run succeeds if max_i late RMS error_i <= this
    controller_model = "nominal"      # see "Sampling the plant" below

    [set]                             # every run: KEY = VALUE, as `--set KEY=VALUE` does
    "simulation.t_final" = 2.0        # nested tables are read leaf by leaf (merged), so
                                      # [set.simulation] t_final = 2.0 means the same

    [replace]                         # every run: replace a whole table of the experiment
    "model.params" = {}               # (here: the controller's model = the plant's nominal)

    [[distributions]]                 # sampled per run, one [[distributions]] per parameter;
                                      # a payload range [kg]: type = "uniform", target =
                                      # "plant.payload", low = 0, high = 1
    type = "relative"                 # "uniform" (low, high), "normal" (mean, std[, low,
    target = "plant.params.a1"        #  high]: truncated), "relative" (percent: uniform in
    percent = 30                      #  ±percent % around the nominal)
    name = "links"                    # optional; grid keys distributions.NAME.FIELD set FIELD
                                      # of every distribution so named (one name for several
                                      # = one uncertainty level swept for all of them)

    [grid]                            # swept: the Cartesian product of every axis, in order,
    "distributions.links.percent" = [10, 30]   # for every variant; a distribution's fields
    "simulation.dt_control" = [1e-3, 2e-3]     # can be swept too

    [grid.variants.computed_torque]   # named variants: one more axis, in file order
    base = "seed_ct_uncertain"        # optional: the variant's own base experiment
    set = {"controller.Kp" = [64, 81]}
    grid = {"controller.Kd" = [[15, 28], [20, 36]]}   # optional: axes of this variant only

    [grid.variants.online_rho.grid]   # the base's robust law, K × ε
    "controller.rho.rate" = [15, 100, 1000]
    "controller.epsilon" = [0, 0.07]

    [grid.variants.fixed_rho.replace] # another type of table (a fixed ρ has no rate):
    "controller.rho" = {type = "fixed", value = 16}    # replace it, do not merge

Overrides, in the order they are applied to each run: the base experiment; the campaign's
``replace`` then ``set``; the variant's ``replace`` then ``set``; the grid values (each value
is assigned at its key as ``--set KEY=VALUE`` does, so a table value replaces the table there);
the sampled values. ``set`` merges and ``replace`` replaces because TOML cannot tell
``[set.simulation]`` (surely "change t_final only") from ``set = {simulation = {...}}``; so
switching a controller's type, which must drop the old type's keys, is a ``replace``.

Grid points are, for each variant (or once, with no variants), the product of the campaign's
axes and the variant's own axes. Points are numbered in that order; run ``i`` is sample
``i % samples`` of point ``i // samples``.

Sampling the plant: an experiment's controller model *inherits* the plant's parameters
(``model.params`` only lists what differs). With ``controller_model = "nominal"`` (the
default) the model keeps the unsampled (nominal) value of every sampled ``plant.params.X`` and
of ``plant.payload`` unless the experiment sets it itself, so sampling the plant is model
uncertainty; ``"sampled"`` lets the model follow the plant (no uncertainty from the draws).

Randomness: sample ``j`` of *every* grid point draws the same values (common random numbers),
so differences between grid points are not sampling noise. Its seed is derived from
(``seed``, ``j``) by :class:`numpy.random.SeedSequence` and stored in the results.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError, apply_override, check_name, parse_section, read_toml
from robustarm.workflows.campaign.distributions import Distribution
from robustarm.workflows.campaign.resolved import CampaignSettings

Override = tuple[str, Any]  # (dotted key, TOML value)
Axis = tuple[str, tuple[Any, ...]]  # (dotted key, the values swept)


@dataclass(frozen=True)
class Variant:
    """A named variant of the base experiment: own base (optional), overrides and axes."""

    name: str
    base: str | None = None
    replacements: tuple[Override, ...] = ()
    overrides: tuple[Override, ...] = ()
    axes: tuple[Axis, ...] = ()


@dataclass(frozen=True, kw_only=True)
class _Settings(CampaignSettings):
    """The typed scalar part of a campaign file (read by :func:`parse_section`)."""

    base: str  # a bundled experiment, or an experiment file (relative to the campaign's folder)
    distributions: tuple[Distribution, ...] = ()  # sampled per run, one per parameter


@dataclass(frozen=True, kw_only=True)
class CampaignFile(CampaignSettings):
    """A campaign file as written, before its base experiments are read.

    folder : the file's folder, against which a relative ``base`` resolves.
    """

    folder: Path
    base: str
    distributions: tuple[Distribution, ...] = ()
    replacements: tuple[Override, ...] = ()
    overrides: tuple[Override, ...] = ()
    axes: tuple[Axis, ...] = ()
    variants: tuple[Variant, ...] = ()


_RAW_KEYS = ("set", "replace", "grid")
_VARIANT_KEYS = ("base", "set", "replace", "grid")


def _check_keys(table: dict[str, Any], allowed: tuple[str, ...], where: str, prefix: str) -> None:
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ConfigError(
            f"{prefix}{unknown[0]}: unknown key in {where}; expected one of "
            + ", ".join(sorted(allowed))
        )


def _overrides(value: Any, path: str) -> tuple[Override, ...]:
    """``set``: KEY = VALUE pairs; nested tables are flattened to their leaves (merged)."""
    if not isinstance(value, dict):
        raise ConfigError(f"{path} = {value!r}: expected a table of KEY = VALUE overrides")
    out: list[Override] = []

    def walk(table: dict[str, Any], prefix: str) -> None:
        for key, item in table.items():
            full = f"{prefix}.{key}" if prefix else key
            if isinstance(item, dict) and item:
                walk(item, full)
            else:
                out.append((full, item))

    walk(value, "")
    return tuple(out)


def _replacements(value: Any, path: str) -> tuple[Override, ...]:
    """``replace``: KEY = TABLE pairs, each table replacing the experiment's table at KEY."""
    if not isinstance(value, dict):
        raise ConfigError(f"{path} = {value!r}: expected a table of KEY = TABLE replacements")
    for key, item in value.items():
        if not isinstance(item, dict):
            raise ConfigError(
                f"{path}.{key} = {item!r}: expected a table (the whole new {key}); "
                "use set to change one value"
            )
    return tuple(value.items())


def _axes(value: Any, path: str, *, variants: bool) -> tuple[tuple[Axis, ...], Any]:
    """``grid``: KEY = [values]; nested tables are namespaces (a swept value is always a list).

    Returns the axes and the raw ``variants`` table (None where absent or not allowed).
    """
    if not isinstance(value, dict):
        raise ConfigError(f"{path} = {value!r}: expected a table of KEY = [values] axes")
    axes: dict[str, tuple[Any, ...]] = {}
    raw_variants = value.get("variants") if variants else None

    def walk(table: dict[str, Any], prefix: str) -> None:
        for key, item in table.items():
            full = f"{prefix}.{key}" if prefix else key
            if not prefix and variants and key == "variants":
                continue
            if isinstance(item, dict):
                walk(item, full)
            elif isinstance(item, list) and item:
                if full in axes:
                    raise ConfigError(f"{path}.{full}: given twice")
                axes[full] = tuple(item)
            else:
                raise ConfigError(
                    f"{path}.{full} = {item!r}: expected a non-empty list of values to sweep"
                )

    walk(value, "")
    return tuple(axes.items()), raw_variants


def _variant(name: str, table: Any, path: str) -> Variant:
    check_name(path, name)  # it names files (heatmap_NAME.png) and table rows
    if not isinstance(table, dict):
        raise ConfigError(f"{path} = {table!r}: expected a table (base, set, replace, grid)")
    _check_keys(table, _VARIANT_KEYS, path, f"{path}.")
    base = table.get("base")
    if base is not None and not isinstance(base, str):
        raise ConfigError(f"{path}.base = {base!r}: expected a string (an experiment)")
    axes, _ = _axes(table.get("grid", {}), f"{path}.grid", variants=False)
    return Variant(
        name=name,
        base=base,
        replacements=_replacements(table.get("replace", {}), f"{path}.replace"),
        overrides=_overrides(table.get("set", {}), f"{path}.set"),
        axes=axes,
    )


def parse_campaign(table: dict[str, Any], *, folder: Path, default_name: str) -> CampaignFile:
    """Read a campaign file's raw TOML table; ConfigError names the key, value and expectation."""
    allowed = tuple(f for f in _Settings.__dataclass_fields__) + _RAW_KEYS
    _check_keys(table, allowed, "the campaign file", "")
    raw = {k: v for k, v in table.items() if k not in _RAW_KEYS}
    dists = raw.get("distributions")
    if dists is not None and not (
        isinstance(dists, list) and all(isinstance(d, dict) for d in dists)
    ):
        raise ConfigError(
            f"distributions = {dists!r}: expected [[distributions]] tables "
            "(type, target and the distribution's parameters)"
        )
    settings: _Settings = parse_section(_Settings, raw)
    targets = [d.target for d in settings.distributions]
    twice = sorted({t for t in targets if targets.count(t) > 1})
    if twice:
        raise ConfigError(f"distributions: two distributions sample the target {twice[0]!r}")
    axes, raw_variants = _axes(table.get("grid", {}), "grid", variants=True)
    variants: tuple[Variant, ...] = ()
    if raw_variants is not None:
        if not isinstance(raw_variants, dict) or not raw_variants:
            raise ConfigError(
                f"grid.variants = {raw_variants!r}: expected tables [grid.variants.NAME]"
            )
        variants = tuple(
            _variant(name, t, f"grid.variants.{name}") for name, t in raw_variants.items()
        )
    shared: dict[str, Any] = {**settings.settings(), "name": settings.name or default_name}
    return CampaignFile(
        **shared,
        folder=folder,
        base=settings.base,
        distributions=settings.distributions,
        replacements=_replacements(table.get("replace", {}), "replace"),
        overrides=_overrides(table.get("set", {}), "set"),
        axes=axes,
        variants=variants,
    )


def read_campaign_file(path: str | Path, overrides: Sequence[str] = ()) -> CampaignFile:
    """Read and check a campaign file (its base experiments are read by :mod:`.grid`).

    overrides : ``KEY=VALUE`` assignments applied to the file's table before it is checked, as
    ``--set`` does for experiment files (e.g. ``samples=1250``, ``chunk_size=500``).
    """
    path = Path(path)
    _, table = read_toml(path, "campaign file")
    for assignment in overrides:
        apply_override(table, assignment)
    try:
        return parse_campaign(table, folder=path.resolve().parent, default_name=path.stem)
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
