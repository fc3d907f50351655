"""Build the real-hardware conditions of an experiment: sensors, actuators, disturbance, grasp.

The [sensors], [actuators], [disturbance] and [plant.payload_change] tables become the objects
of :mod:`robustarm.hardware`; an absent table, or one that sets nothing, is ``None`` so that
the run is exactly the ideal one (and may take the compiled engine).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from robustarm.config import ConfigError, ExperimentConfig
from robustarm.hardware import PayloadChange, Sensors
from robustarm.models.base import Model
from robustarm.plant import Plant
from robustarm.resources import InputError

T = TypeVar("T")


def _checked(section: str, make: Callable[[], T], n: int | None = None) -> T:
    """``make()`` (and its ``check_size(n)``), a ValueError made a ConfigError naming the
    section, as every other table's errors are."""
    try:
        part = make()
        if n is not None:
            checker: Any = part
            checker.check_size(n)
    except ValueError as exc:
        raise ConfigError(f"{section}.{exc}") from None
    return part


def build_sensors(config: ExperimentConfig, n: int) -> Sensors | None:
    """The sensors of ``[sensors]`` seeded by simulation.noise_seed; None if they read the truth."""
    c = config.sensors
    if c is None:
        return None
    sensors = _checked(
        "sensors",
        lambda: Sensors(
            noise_q=c.noise_q,
            noise_dq=c.noise_dq,
            resolution=c.resolution,
            velocity=c.velocity,
            seed=config.simulation.noise_seed,
        ),
        n,
    )
    return sensors if sensors.active else None


def build_plant(config: ExperimentConfig, model: Model, after_change: Model | None) -> Plant:
    """The plant: ``model`` with the actuators, disturbance and payload change of the config.

    after_change : the plant's model after [plant.payload_change]
    (:func:`robustarm.config.builders.robot.build_model_set`).
    """
    n = model.n
    actuators = disturbance = change = None
    if (a := config.actuators) is not None:
        actuators = _checked("actuators", lambda: a, n)
    if (d := config.disturbance) is not None:
        disturbance = _checked("disturbance", lambda: d, n)
    grasp = config.plant.payload_change
    if grasp is not None and after_change is not None:
        model_after = after_change
        change = _checked(
            "plant.payload_change", lambda: PayloadChange(time=grasp.time, model=model_after)
        )
    engine = None
    if config.plant.engine == "mujoco":
        engine = _mujoco(config, model, change)
    return Plant(model, actuators=actuators, disturbance=disturbance, payload_change=change,
                 engine=engine)  # fmt: skip


def _mujoco(config: ExperimentConfig, model: Model, change: Any) -> Any:
    """The MuJoCo engine of a tree plant, or ConfigError saying what MuJoCo can take."""
    from robustarm.models.tree.mjcf import joint_values
    from robustarm.models.tree.model import PinocchioModel
    from robustarm.models.tree.mujoco_engine import MujocoEngine

    if not isinstance(model, PinocchioModel):
        raise ConfigError(
            f"plant.engine = 'mujoco' needs a rigid-body tree, not a {type(model).__name__}: a "
            "URDF, or a built-in tree robot (two_link_pinocchio, scara_pinocchio, panda, ur5)"
        )
    if change is not None:
        raise ConfigError("plant.engine = 'mujoco': a payload change is not supported there yet")
    m = config.plant.mujoco
    n = model.n
    own = joint_values(n, damping=m.damping, frictionloss=m.frictionloss)  # checked, n each
    # The plant's own friction ([plant.friction], an identified model's) is MuJoCo's too: its
    # viscous coefficients add to the joints' damping, its Coulomb ones to their friction loss
    # (MuJoCo's dry friction), so switching the engine does not drop it.
    friction = model.joint_friction

    def total(key: str, plant: tuple[float, ...]) -> tuple[float, ...]:
        return tuple(np.asarray(own[key]) + np.asarray(plant or np.zeros(n)))

    damping = total("damping", friction.viscous)
    frictionloss = total("frictionloss", friction.coulomb)
    if m.source == "urdf":
        p = config.plant
        if p.urdf is None or p.payload or p.locked_joints:
            raise ConfigError(
                "plant.mujoco.source = 'urdf': MuJoCo reads the plant's URDF file itself, so the "
                "plant must be a URDF (plant.urdf) with no payload and no locked joints; use "
                "source = 'tree' for the others"
            )
        try:
            return MujocoEngine.from_urdf(p.urdf, model, balance=p.balance_inertia,
                                          damping=damping, frictionloss=frictionloss,
                                          armature=m.armature)  # fmt: skip
        except InputError as error:  # the file is gone, too large, not XML
            raise ConfigError(f"plant.urdf: {error}") from None
    return MujocoEngine.from_tree(model, damping=damping, frictionloss=frictionloss,
                                  armature=m.armature)  # fmt: skip


def _short(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def describe_conditions(config: ExperimentConfig) -> list[str]:
    """The active conditions in words, one item each (empty for an ideal run)."""
    parts = []
    s = config.sensors
    if s is not None:
        sensed = []
        if any(s.noise_q):
            sensed.append(f"σ_q={_short(s.noise_q)} rad")
        if any(s.noise_dq):
            sensed.append(f"σ_q̇={_short(s.noise_dq)} rad/s")
        if s.resolution:
            sensed.append(f"encoder step {_short(s.resolution)} rad")
        if s.velocity == "difference":
            sensed.append("q̇ by differencing")
        if sensed:
            parts.append(f"sensors: {', '.join(sensed)} (seed {config.simulation.noise_seed})")
    a = config.actuators
    if a is not None and a.torque_limit:
        parts.append(f"|τ| <= {_short(a.torque_limit)} N·m")
    if a is not None and a.rate_limit:
        parts.append(f"|τ̇| <= {_short(a.rate_limit)} N·m/s")
    d = config.disturbance
    if d is not None and any(any(v) for v in (d.constant, d.amplitude, d.step)):
        terms = []
        if any(d.constant):
            terms.append(_short(d.constant))
        if any(d.amplitude):
            terms.append(f"{_short(d.amplitude)} sin({_short(d.omega)} t)")
        if any(d.step):
            terms.append(f"{_short(d.step)} from {d.step_time:g} s")
        parts.append(f"disturbance {' + '.join(terms)} N·m")
    g = config.plant.payload_change
    if g is not None:
        parts.append(f"payload -> {g.payload:g} kg at t = {g.time:g} s")
    if config.simulation.delay_samples:
        parts.append("torque applied one sample late")
    return parts
