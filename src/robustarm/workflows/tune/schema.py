"""Tuning files: the typed schema of ``robustarm tune FILE`` and its reader.

A tuning file is TOML::

    name = "two_link_30pct"          # default: the file's stem
    notes = "..."
    base = "seed_adaptive_k1000_eps007"   # the starting design: a bundled experiment or a file
                                          # (default: the uncertainty campaign's base)
    uncertainty = "seed_uncertain_30pct"  # a campaign file (or a shipped campaign's name):
                                          # its distributions, [replace], [set] and
                                          # controller_model are the set of plants; its grid
                                          # and variants are not read (see variants_as_plants)
    samples = 48          # plants per trial, the same plants for every trial
    holdout = 1000        # fresh plants the best and the start are re-evaluated on
    seed = 2024           # the plants' and the sampler's seed
    trials = 200          # the budget: trials in the study, all processes together
    timeout = 240         # [s] optional: stop starting trials after this long (this process)
    sampler = "tpe"       # "tpe", "cmaes", "nsga2", "random" (default: tpe, nsga2 for several
                          # objectives)

    [set]                 # every trial: KEY = VALUE, as --set does (after the campaign's)
    "simulation.t_final" = 10.0
    [replace]             # every trial: replace a whole table

    [[distributions]]     # inline uncertainty (added to the campaign's), as in campaign files
    type = "uniform"
    target = "plant.payload"
    low = 0
    high = 1

    [[parameters]]        # what is tuned; see robustarm.workflows.tune.space for every type
    type = "natural"      # K_P = ω_n², K_D = 2 ζ ω_n per joint
    omega_n = [2, 60]
    zeta = [0.5, 3]

    [[objectives]]        # one: the best design; several: the Pareto front (NSGA-II)
    metric = "late_max_error"     # see robustarm.workflows.tune.objective.METRICS
    statistic = "p95"             # "mean", "median", "max", "min" or "pNN" (a quantile)
    joints = "max"                # per-joint metrics: the worst joint ("max"), "sum", "mean"

    [[constraints]]       # a design must meet each one; infeasible designs never win
    metric = "max_torque"
    max = [87, 87, 87, 87, 12, 12, 12]    # a bound, or one per joint
    at = "every"                          # on every plant, or at a quantile "p95"

Everything is checked when the file is read (every parameter at both ends of its range builds a
valid experiment), before a folder is made or a plant is simulated.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from robustarm.config import ConfigError, parse_section, read_overridden
from robustarm.workflows.campaign.distributions import Distribution
from robustarm.workflows.campaign.grid import resolve_base
from robustarm.workflows.campaign.schema import CampaignFile, parse_campaign, read_campaign_file
from robustarm.workflows.campaign.shipped import resolve_campaign
from robustarm.workflows.tune.objective import Constraint, Objective
from robustarm.workflows.tune.space import Parameter

Sampler = Literal["tpe", "cmaes", "nsga2", "random"]


MAX_COUNT = 1_000_000  # plants a trial, hold-out plants, trials


@dataclass(frozen=True, kw_only=True)
class _Settings:
    """The typed part of a tuning file (read by :func:`parse_section`)."""

    name: str = ""
    notes: str = ""
    base: str = ""
    uncertainty: str = ""
    variants_as_plants: bool = False
    controller_model: Literal["nominal", "sampled"] | None = None
    samples: int = 32
    holdout: int = 1000
    seed: int = 0
    trials: int = 50
    timeout: float | None = None
    sampler: Sampler | None = None
    distributions: tuple[Distribution, ...] = ()
    parameters: tuple[Parameter, ...] = ()
    objectives: tuple[Objective, ...] = ()
    constraints: tuple[Constraint, ...] = ()

    def __post_init__(self) -> None:
        for key in ("samples", "holdout", "trials"):
            if not 1 <= getattr(self, key) <= MAX_COUNT:
                raise ConfigError(
                    f"{key} = {getattr(self, key)!r}: expected an integer in 1..{MAX_COUNT:,} "
                    "(a larger set of plants is a campaign's)"
                )
        if self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r}: expected an integer >= 0")
        if self.timeout is not None and not self.timeout > 0:
            raise ConfigError(f"timeout = {self.timeout!r}: expected a positive time [s]")
        if not self.objectives:
            raise ConfigError(
                "objectives: expected at least one [[objectives]] table (metric, statistic)"
            )
        if self.sampler == "cmaes" and len(self.objectives) > 1:
            raise ConfigError('sampler = "cmaes": one objective only; use "nsga2" for several')


@dataclass(frozen=True, kw_only=True)
class TuningFile:
    """A tuning file, read and checked: the uncertainty set as a campaign file (no grid unless
    variants_as_plants), and what is tuned, how it is scored and the budget. text : the file."""

    name: str
    notes: str
    campaign: CampaignFile
    samples: int
    holdout: int
    seed: int
    trials: int
    timeout: float | None
    sampler: Sampler
    parameters: tuple[Parameter, ...]
    objectives: tuple[Objective, ...]
    constraints: tuple[Constraint, ...] = ()
    text: str = field(default="", repr=False)

    @property
    def multi_objective(self) -> bool:
        return len(self.objectives) > 1


_RAW_KEYS = ("set", "replace")


def _uncertainty(settings: _Settings, folder: Path) -> CampaignFile | None:
    if not settings.uncertainty:
        return None
    path = resolve_campaign(settings.uncertainty)
    if not path.is_absolute() and not path.exists():
        path = folder / settings.uncertainty
    try:
        return read_campaign_file(path)
    except ConfigError as exc:
        raise ConfigError(f"uncertainty = {settings.uncertainty!r}: {exc}") from None


PATH_KEYS = ("plant.urdf", "model.file")  # values that name files, relative to their file


def _anchored(key: str, value: Any, folder: Path) -> Any:
    if key in PATH_KEYS and isinstance(value, str) and not Path(value).is_absolute():
        return str((folder / value).resolve())
    return value


def _borrowed(source: CampaignFile) -> CampaignFile:
    """The uncertainty campaign with the files its overrides, axes and variants name made
    absolute against its own folder: the tuning file, which borrows them, may be elsewhere
    (identify's campaign names its plants as plants/plant_1.urdf, beside it)."""
    folder = source.folder

    def pairs(overrides: tuple[Any, ...]) -> tuple[Any, ...]:
        return tuple((k, _anchored(k, v, folder)) for k, v in overrides)

    def axes(axes: tuple[Any, ...]) -> tuple[Any, ...]:
        return tuple((k, tuple(_anchored(k, v, folder) for v in vals)) for k, vals in axes)

    variants = []
    for v in source.variants:
        base = v.base
        if base is not None and (folder / base).is_file():
            base = str((folder / base).resolve())
        variants.append(dataclasses.replace(v, base=base, overrides=pairs(v.overrides),
                                            axes=axes(v.axes)))  # fmt: skip
    return dataclasses.replace(source, overrides=pairs(source.overrides),
                               axes=axes(source.axes), variants=tuple(variants))  # fmt: skip


def parse_tuning(table: dict[str, Any], *, folder: Path, default_name: str,
                 scored_only: bool = False) -> TuningFile:  # fmt: skip
    """Read a tuning file's raw TOML table; ConfigError names the key, value and expectation.

    scored_only : a design scored as it is, with no [[parameters]] (a league's fixed entry)."""
    allowed = {f.name for f in dataclasses.fields(_Settings)} | set(_RAW_KEYS)
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: unknown key in the tuning file; expected one of "
            + ", ".join(sorted(allowed))
        )
    for key in ("distributions", "parameters", "objectives", "constraints"):
        value = table.get(key)
        if value is not None and not (
            isinstance(value, list) and all(isinstance(v, dict) for v in value)
        ):
            raise ConfigError(f"{key} = {value!r}: expected [[{key}]] tables")
    raw = {k: v for k, v in table.items() if k not in _RAW_KEYS}
    settings: _Settings = parse_section(_Settings, raw)
    if not settings.parameters and not scored_only:
        raise ConfigError("parameters: expected at least one [[parameters]] table to tune")
    names = [p.stem() for p in settings.parameters]
    twice_named = sorted({s for s in names if names.count(s) > 1})
    if twice_named:
        raise ConfigError(
            f'parameters: two parameters are named {twice_named[0]!r}; give one a name = "..."'
        )
    source = _uncertainty(settings, folder)
    source = None if source is None else _borrowed(source)
    base = settings.base or (source.base if source else "")
    if not base:
        raise ConfigError(
            "base is missing: expected the starting experiment (a bundled experiment or a file), "
            "or an uncertainty campaign whose base it is"
        )
    base_folder = folder if settings.base else (source.folder if source else folder)
    base_path = str(resolve_base(base, base_folder))  # absolute: the folder no longer matters
    own = parse_campaign(
        {
            "base": base_path,
            **{k: table[k] for k in ("set", "replace") if k in table},
            **({"distributions": table["distributions"]} if "distributions" in table else {}),
        },
        folder=folder,
        default_name=default_name,
    )
    distributions = (source.distributions if source else ()) + own.distributions
    targets = [d.target for d in distributions]
    twice = sorted({t for t in targets if targets.count(t) > 1})
    if twice:
        raise ConfigError(f"distributions: two distributions sample the target {twice[0]!r}")
    controller_model = settings.controller_model or (
        source.controller_model if source else "nominal"
    )
    campaign = CampaignFile(
        name=settings.name or default_name,
        folder=folder,
        base=base_path,
        samples=settings.samples,
        seed=settings.seed,
        controller_model=controller_model,
        distributions=distributions,
        replacements=(source.replacements if source else ()) + own.replacements,
        overrides=(source.overrides if source else ()) + own.overrides,
        axes=source.axes if source and settings.variants_as_plants else (),
        variants=source.variants if source and settings.variants_as_plants else (),
    )
    sampler: Sampler = settings.sampler or ("nsga2" if len(settings.objectives) > 1 else "tpe")
    return TuningFile(
        name=settings.name or default_name,
        notes=settings.notes,
        campaign=campaign,
        samples=settings.samples,
        holdout=settings.holdout,
        seed=settings.seed,
        trials=settings.trials,
        timeout=settings.timeout,
        sampler=sampler,
        parameters=settings.parameters,
        objectives=settings.objectives,
        constraints=settings.constraints,
    )


def read_tuning_file(
    path: str | Path, overrides: tuple[str, ...] = (), *, scored_only: bool = False
) -> TuningFile:
    """Read a tuning file (``overrides``: ``KEY=VALUE`` on its table, as ``--set`` does;
    ``scored_only``: no [[parameters]] needed)."""
    path = Path(path)
    text, table = read_overridden(path, "tuning file", overrides)
    try:
        tuning = parse_tuning(table, folder=path.resolve().parent, default_name=path.stem,
                              scored_only=scored_only)  # fmt: skip
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    return dataclasses.replace(tuning, text=text)
