"""Build objects from a validated experiment config: the one place where strings become objects."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.config import (
    AdaptiveRhoConfig,
    BoundRhoConfig,
    ComputedTorqueConfig,
    ConfigError,
    ConstantGainConfig,
    ExperimentConfig,
    FixedRhoConfig,
    FourierConfig,
    HoldConfig,
    NonlinearKdConfig,
    NonlinearKpConfig,
    PDGravityConfig,
    PDPlusConfig,
    QuinticConfig,
    RaisedCosineConfig,
    RhoConfig,
    SinusoidConfig,
    SlidingModeConfig,
    SlotineLiConfig,
    TrajectoryConfig,
)
from robustarm.config.builders.conditions import build_plant, build_sensors
from robustarm.config.builders.robot import build_model_set
from robustarm.control import (
    AdaptiveRho,
    BoundRho,
    ComputedTorque,
    ConstantGain,
    Controller,
    FixedRho,
    Gain,
    NonlinearDerivativeGain,
    NonlinearProportionalGain,
    PDPlus,
    RhoLaw,
    RobustInverseDynamics,
)
from robustarm.control.pd_gravity import PDGravity
from robustarm.control.sliding_mode import SlidingMode
from robustarm.control.slotine_li import SlotineLi
from robustarm.models.base import Model
from robustarm.options import check_options
from robustarm.plant import Plant
from robustarm.trajectories import Fourier, Hold, Quintic, Sinusoid, Trajectory


@dataclass(frozen=True)
class Experiment:
    """Everything :func:`robustarm.simulate.simulate` needs, built from one config."""

    config: ExperimentConfig
    plant: Plant
    model: Model
    controller: Controller
    trajectory: Trajectory
    options: dict[str, Any]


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


def build_rho(config: RhoConfig) -> RhoLaw:
    match config:
        case FixedRhoConfig():
            return FixedRho(config.value)
        case BoundRhoConfig():
            return BoundRho(alpha=config.alpha, Q_M=config.Q_M, Phi=config.Phi, B_M=config.B_M)
        case AdaptiveRhoConfig():
            try:
                return AdaptiveRho(
                    rate=config.rate,
                    rho0=config.rho0,
                    dead_zone=config.dead_zone,
                    vdot_threshold=config.vdot_threshold,
                    leakage=config.leakage,
                    rho_max=float("inf") if config.rho_max is None else config.rho_max,
                )
            except ValueError as exc:  # AdaptiveRho names the field; the file's key is rho.<field>
                raise ValueError(f"rho.{exc}") from None
    raise AssertionError(config)


def build_gain(config: NonlinearKpConfig | NonlinearKdConfig | ConstantGainConfig) -> Gain:
    match config:
        case ConstantGainConfig():
            return ConstantGain(config.matrix)  # type: ignore[arg-type]
        case NonlinearKpConfig():
            return NonlinearProportionalGain(config.k, config.c, config.off_diagonal)
        case NonlinearKdConfig():
            return NonlinearDerivativeGain(config.h, config.r, config.s)
    raise AssertionError(config)


def build_controller(config: ExperimentConfig, model: Model) -> Controller:
    c = config.controller
    if isinstance(c, ComputedTorqueConfig):
        return ComputedTorque(model, np.asarray(c.Kp), np.asarray(c.Kd))
    if isinstance(c, PDPlusConfig):
        return PDPlus(model, build_gain(c.Kp), build_gain(c.Kd))
    if isinstance(c, PDGravityConfig):
        return PDGravity(model, np.asarray(c.Kp), np.asarray(c.Kd))
    if isinstance(c, SlidingModeConfig):
        return SlidingMode(
            model, np.asarray(c.Lambda), np.asarray(c.Kd), np.asarray(c.k), np.asarray(c.phi)
        )
    if isinstance(c, SlotineLiConfig):
        return SlotineLi(
            model, np.asarray(c.Lambda), np.asarray(c.Kd), np.asarray(c.Gamma), c.torque_limit
        )
    P = None if c.P is None else np.asarray(c.P)
    return RobustInverseDynamics(
        model,
        np.asarray(c.Kp),
        np.asarray(c.Kd),
        build_rho(c.rho),
        P=P,
        epsilon=c.epsilon,
        vdot_source=c.vdot_source,
        vdot_filter_time=c.vdot_filter_time,
    )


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
    options = {
        "t_final": sim.t_final,
        "dt_control": sim.dt_control,
        "substeps": sim.substeps,
        "q0": None if sim.q0 is None else np.asarray(sim.q0),
        "dq0": None if sim.dq0 is None else np.asarray(sim.dq0),
        "divergence_bound": sim.divergence_bound,
        "sensors": build_sensors(config, n),
        "delay_samples": sim.delay_samples,
    }
    try:
        check_options(sim.t_final, sim.dt_control, sim.substeps, sim.divergence_bound)
    except ValueError as exc:
        raise ConfigError(f"simulation.{exc}") from None
    plant = build_plant(config, plant_model, after_change)
    return Experiment(config, plant, model, controller, trajectory, options)
