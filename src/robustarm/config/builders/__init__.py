"""Build objects from a validated experiment config: the one place where strings become objects."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.config import (
    ConfigError,
    ExperimentConfig,
    FourierConfig,
    HoldConfig,
    QuinticConfig,
    RaisedCosineConfig,
    SinusoidConfig,
    TrajectoryConfig,
)
from robustarm.config.builders.conditions import build_plant, build_sensors
from robustarm.config.builders.robot import build_model_set
from robustarm.config.controllers import build_controller_from, build_gain, build_rho
from robustarm.control import Controller
from robustarm.models.base import Model
from robustarm.plant import Plant
from robustarm.simulate import SimulationOptions
from robustarm.trajectories import Fourier, Hold, Quintic, Sinusoid, Trajectory


@dataclass(frozen=True)
class Experiment:
    """Everything :func:`robustarm.simulate.simulate` needs, built from one config."""

    config: ExperimentConfig
    plant: Plant
    model: Model
    controller: Controller
    trajectory: Trajectory
    options: SimulationOptions


def build_trajectory(config: TrajectoryConfig) -> Trajectory:
    match config:
        case RaisedCosineConfig():
            return Sinusoid.raised_cosine(config.start, config.amplitude, config.omega)
        case SinusoidConfig():
            return Sinusoid(config.offset, config.amplitude, config.omega, config.phase)
        case QuinticConfig():
            return Quintic(config.times, config.points)
        case HoldConfig():
            return Hold(config.position)
        case FourierConfig():
            return Fourier(config.omega, config.offset, config.sine, config.cosine)
    raise AssertionError(config)


# Built controllers by their table and model, where both are values (a closed form's numbers):
# a campaign's or a tuning's plants share the controller's model, and building the law (P's
# Lyapunov solution, the gains' checks) was half of each run's set-up. Controllers are frozen.
_BUILT: dict[Any, Controller] = {}
_BUILT_MAX = 256


def build_controller(config: ExperimentConfig, model: Model) -> Controller:
    """The ``[controller]`` table's law on the controller's model, through the registry
    (:mod:`robustarm.config.controllers`); ValueError naming the known types for another."""
    key = (config.controller, model)
    try:
        hash(key)
    except TypeError:  # a model holding objects (a Pinocchio tree): built every time
        return build_controller_from(config.controller, model)
    if key not in _BUILT:
        if len(_BUILT) >= _BUILT_MAX:
            _BUILT.clear()
        _BUILT[key] = build_controller_from(config.controller, model)
    return _BUILT[key]


def build(config: ExperimentConfig) -> Experiment:
    """Build plant, controller's model, controller and trajectory; ConfigError on bad values."""
    plant_model, model, after_change = build_model_set(config)
    n = plant_model.n
    try:
        trajectory = build_trajectory(config.trajectory)
    except ValueError as exc:
        raise ConfigError(f"trajectory: {exc}") from None
    if trajectory.n != n:
        raise ConfigError(f"trajectory: has {trajectory.n} joints, expected {n} (the robot's)")
    try:
        controller = build_controller(config, model)
    except ValueError as exc:
        raise ConfigError(f"controller: {exc}") from None
    sim = config.simulation
    for name in ("q0", "dq0"):
        value = getattr(sim, name)
        if value is not None and len(value) != n:
            raise ConfigError(f"simulation.{name} = {list(value)}: expected {n} values")
    try:
        options = SimulationOptions(
            t_final=sim.t_final,
            dt_control=sim.dt_control,
            substeps=sim.substeps,
            q0=None if sim.q0 is None else np.asarray(sim.q0),
            dq0=None if sim.dq0 is None else np.asarray(sim.dq0),
            divergence_bound=sim.divergence_bound,
            sensors=build_sensors(config, n),
            delay_samples=sim.delay_samples,
        )
    except ValueError as exc:
        raise ConfigError(f"simulation.{exc}") from None
    plant = build_plant(config, plant_model, after_change)
    return Experiment(config, plant, model, controller, trajectory, options)


__all__ = [
    "Experiment",
    "build",
    "build_controller",
    "build_gain",
    "build_rho",
    "build_trajectory",
]
