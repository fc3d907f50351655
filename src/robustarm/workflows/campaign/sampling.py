"""From a run index to its validated experiment: seed, draws, nominal values, overrides.

Determinism: run ``i`` is sample ``j = i % samples`` of point ``i // samples``; its seed is a
pure function of (campaign seed, j) through :class:`numpy.random.SeedSequence`, so the table
does not depend on which worker ran it, in which chunk, or in which order. No global RNG.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from robustarm.config import ConfigError, ExperimentConfig, parse_experiment
from robustarm.models.robots import builtin_robots, load_robot
from robustarm.workflows.campaign.overrides import apply
from robustarm.workflows.campaign.resolved import Campaign, GridPoint

PLANT_PARAMS = "plant.params."
PLANT_PAYLOAD = "plant.payload"


@dataclass(frozen=True)
class RunSpec:
    """One run: its index, grid point, sample, seed, sampled values and experiment.

    sampled : (target key, value) per distribution, in the target's units.
    """

    index: int
    point: GridPoint
    sample: int
    seed: int
    sampled: tuple[tuple[str, float], ...]
    config: ExperimentConfig


def sample_seed(campaign_seed: int, sample: int) -> int:
    """The seed of sample ``sample`` : an integer in [0, 2⁶³) (fits a signed 64-bit column)."""
    state = np.random.SeedSequence([campaign_seed, sample]).generate_state(1, np.uint64)
    return int(state[0] >> np.uint64(1))


def noise_seed(campaign_seed: int, sample: int, experiment_seed: int) -> int:
    """The sensors' seed of a run : an integer in [0, 2⁶³), from (campaign seed, sample, the
    experiment's own simulation.noise_seed), independent of :func:`sample_seed`'s stream."""
    entropy = [campaign_seed, sample, experiment_seed, 1]  # the trailing 1: "noise"
    state = np.random.SeedSequence(entropy).generate_state(1, np.uint64)
    return int(state[0] >> np.uint64(1))


def draws(seed: int, n: int) -> np.ndarray:
    """The uniform variates u : (n,) in [0, 1), one per distribution in file order."""
    return np.random.default_rng(seed).random(n)


def _parse(table: dict[str, Any], where: str) -> ExperimentConfig:
    try:
        config: ExperimentConfig = parse_experiment(table)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    return config


@functools.lru_cache(maxsize=64)
def _robot_default(robot: str | None, name: str) -> float | None:
    """A built-in closed-form robot's default value of parameter ``name``."""
    if robot is None or robot not in builtin_robots():
        return None
    params = getattr(load_robot(robot), "params", None)
    if params is None or not dataclasses.is_dataclass(params):
        return None
    value = getattr(params, name, None)
    return None if value is None else float(value)


def _inherits(config: ExperimentConfig) -> bool:
    """Whether the controller's model starts from the plant's parameters (build_models)."""
    return config.plant.urdf is None and config.model.robot in (None, config.plant.robot)


def nominal(config: ExperimentConfig, target: str) -> float | None:
    """The value of ``target`` (a dotted key) in ``config``; None where it is not a number.

    A plant parameter the experiment does not set has its built-in robot's default; a model
    parameter it does not set is the plant's (or the model robot's default), as
    :func:`robustarm.config.builders.robot.build_models` builds it.
    """
    parts = target.split(".")
    if len(parts) == 3 and parts[1] == "params" and parts[0] in ("plant", "model"):
        section = config.plant if parts[0] == "plant" else config.model
        if parts[2] in section.params:
            return float(section.params[parts[2]])
        if parts[0] == "model" and _inherits(config):
            return nominal(config, PLANT_PARAMS + parts[2])
        robot = config.plant.robot if parts[0] == "plant" else config.model.robot
        return None if config.plant.urdf is not None else _robot_default(robot, parts[2])
    node: Any = config
    for part in parts:
        if dataclasses.is_dataclass(node) and part in {f.name for f in dataclasses.fields(node)}:
            node = getattr(node, part)
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            return None
    if isinstance(node, int | float) and not isinstance(node, bool):
        return float(node)
    return None


def _pins(config: ExperimentConfig, targets: Sequence[str]) -> list[tuple[str, float]]:
    """Model values that keep the controller's model at the nominal plant (see schema)."""
    pins = []
    for target in targets:
        if target.startswith(PLANT_PARAMS) and target.count(".") == 2:
            name = target.rsplit(".", 1)[1]
            value = nominal(config, target)
            if _inherits(config) and name not in config.model.params and value is not None:
                pins.append((f"model.params.{name}", value))
        elif target == PLANT_PAYLOAD and config.model.payload is None:
            pins.append(("model.payload", config.plant.payload))
    return pins


def point_config(
    point: GridPoint,
    controller_model: Literal["nominal", "sampled"],
    u: Sequence[float] | np.ndarray,
    where: str = "",
) -> tuple[tuple[tuple[str, float], ...], ExperimentConfig]:
    """The sampled values and the experiment of ``point`` at the variates ``u`` : (n_dist,)."""
    where = where or f"grid point {point.index} ({point.label})"
    unsampled = _parse(point.table, where)
    table = copy.deepcopy(point.table)
    if controller_model == "nominal":
        for key, value in _pins(unsampled, [d.target for d in point.distributions]):
            apply(table, key, value, where)
    sampled = []
    for dist, ui in zip(point.distributions, u, strict=True):
        value = dist.value(float(ui), nominal(unsampled, dist.target))
        sampled.append((dist.target, value))
        apply(table, dist.target, value, where)
    return tuple(sampled), _parse(table, where)


def check_nominals(point: GridPoint, where: str) -> None:
    """ConfigError where a relative distribution's target has no numeric nominal value."""
    unsampled = _parse(point.table, where)
    for dist in point.distributions:
        if not dist.needs_nominal or nominal(unsampled, dist.target):
            continue
        parts = dist.target.split(".")
        robot = unsampled.plant.robot if parts[0] == "plant" else unsampled.model.robot
        params = getattr(load_robot(robot), "params", None) if robot in builtin_robots() else None
        if len(parts) == 3 and parts[1] == "params" and dataclasses.is_dataclass(params):
            names = sorted(f.name for f in dataclasses.fields(params))
            if parts[2] not in names:
                raise ConfigError(
                    f"{where}: distribution on {dist.target}: unknown parameter of the "
                    f"{robot} robot; expected one of {', '.join(names)}"
                )
        raise ConfigError(
            f"{where}: distribution on {dist.target}: the experiment has no non-zero number there "
            "to take ±percent % of; use a uniform or normal distribution"
        )


def sample_config(
    campaign: Campaign, point: GridPoint, sample: int, where: str
) -> tuple[int, tuple[tuple[str, float], ...], ExperimentConfig]:
    """Sample ``sample`` of ``point`` (any point: a tuning passes its designed ones): its seed,
    sampled values and experiment; ConfigError naming ``where`` if the experiment is invalid."""
    seed = sample_seed(campaign.seed, sample)
    u = draws(seed, len(point.distributions))
    sampled, config = point_config(point, campaign.controller_model, u, where)
    # The sensors' noise (docs/conditions.md) gets a seed of its own from the campaign seed,
    # the sample and the experiment's simulation.noise_seed: sample j reads the same noise in
    # every variant (as it is the same arm in every variant), a grid over simulation.noise_seed
    # changes the noise, and the noise is a stream apart from the parameter draws.
    noise = noise_seed(campaign.seed, sample, config.simulation.noise_seed)
    config = dataclasses.replace(
        config, simulation=dataclasses.replace(config.simulation, noise_seed=noise)
    )
    return seed, sampled, config


def run_spec(campaign: Campaign, index: int) -> RunSpec:
    """Everything about run ``index`` : ConfigError if its sampled experiment is invalid."""
    if not 0 <= index < campaign.n_runs:
        raise IndexError(f"run {index}: the campaign has runs 0 to {campaign.n_runs - 1}")
    point = campaign.points[index // campaign.samples]
    sample = index % campaign.samples
    where = f"run {index} ({point.label}, sample {sample})"
    seed, sampled, config = sample_config(campaign, point, sample, where)
    return RunSpec(index, point, sample, seed, sampled, config)
