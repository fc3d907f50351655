"""Build the plant's model and the controller's model from the [plant] and [model] tables.

A robot is a built-in one (:func:`robustarm.models.robots.builtin_robots`) or a URDF file.
Closed-form robots (those with a frozen ``params`` dataclass) take parameter overrides; rigid-
body trees take scale/offset/replace changes (:mod:`robustarm.models.tree.wrong_copy`). The payload
is set last, through each model's ``with_payload(mass)``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.config import (
    ChainConfig,
    ConfigError,
    ExperimentConfig,
    FrictionConfig,
    ModelConfig,
    TreeChangeConfig,
    load_table,
    parse_section,
)
from robustarm.models.base import Model
from robustarm.models.friction import Friction
from robustarm.models.robots import builtin_robots, load_robot

# The parameter a closed form's with_payload() sets; the config says it once, as `payload`.
PAYLOAD_FIELD = "m_p"


def _friction(config: FrictionConfig, path: str) -> Friction:
    try:
        return Friction(viscous=config.viscous, coulomb=config.coulomb)
    except ValueError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _chain(config: ChainConfig) -> Model:
    """A programmatic chain from its config, as a Pinocchio tree."""
    from robustarm.models.bodies import Placement, RigidBody
    from robustarm.models.tree.build import from_chain
    from robustarm.models.tree.chain import BodyChain, ChainJoint

    def inertia(values: Any) -> Any:
        matrix = np.asarray(values, dtype=float)
        return tuple(map(tuple, np.diag(matrix) if matrix.ndim == 1 else matrix))

    def vector3(values: tuple[float, ...]) -> Any:
        # Length 3 is checked by the constructors, with a message naming the quantity.
        return tuple(values)

    try:
        joints = tuple(
            ChainJoint(
                name=j.name,
                kind=j.kind,
                axis=vector3(j.axis),
                placement=Placement(vector3(j.xyz), vector3(j.rpy)),
                bodies=tuple(
                    RigidBody(b.mass, vector3(b.com), inertia(b.inertia)) for b in j.bodies
                ),
                rotor_inertia=j.rotor_inertia,
                gear_ratio=j.gear_ratio,
            )
            for j in config.joints
        )
        tip = Placement(vector3(config.tip_xyz))
        return from_chain(BodyChain(joints, vector3(config.gravity), tip))
    except ValueError as exc:
        raise ConfigError(f"plant.chain: {exc}") from None


def _load(
    robot: str,
    urdf: str | None,
    locked: tuple[str, ...],
    tip: str,
    path: str,
    balance: bool = False,
) -> Model:
    if urdf is not None:
        from robustarm.models.tree.physics import check_urdf_source

        try:
            # a bad file is refused before Pinocchio is imported
            checked = check_urdf_source(urdf, "balance" if balance else "refuse")
            from robustarm.models.tree.build import from_urdf

            return from_urdf(checked, locked_joints=locked, tip_frame=tip)
        except ValueError as exc:  # RobotDescriptionError names the file
            raise ConfigError(f"{path}.urdf: {exc}") from None
    if robot not in builtin_robots():
        raise ConfigError(
            f"{path}.robot = {robot!r}: expected a built-in robot ({', '.join(builtin_robots())})"
            " or a urdf file"
        )
    return load_robot(robot)


def _with_params(model: Model, changes: dict[str, float], path: str, robot: str) -> Model:
    if not changes:
        return model
    params = getattr(model, "params", None)
    if params is None or not dataclasses.is_dataclass(params):
        raise ConfigError(
            f"{path}: the robot {robot!r} is a rigid-body tree without closed-form parameters; "
            "change it with [[model.changes]]"
        )
    names = {f.name for f in dataclasses.fields(params)} - {PAYLOAD_FIELD}
    for key in changes:
        if key == PAYLOAD_FIELD:
            raise ConfigError(f"{path}.{key}: set the payload with plant.payload / model.payload")
        if key not in names:
            raise ConfigError(
                f"{path}.{key}: unknown parameter of the {robot} robot; expected one of "
                + ", ".join(sorted(names))
            )
    try:
        return dataclasses.replace(model, params=dataclasses.replace(params, **changes))  # type: ignore[type-var]
    except ValueError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _midpoints(model: Model, explicit: dict[str, float]) -> Model:
    """Every centre of mass at the middle of its link: l_i = a_i / 2 (the two-link's reading)."""
    params: Any = getattr(model, "params", None)
    if params is None:
        raise ConfigError("model.com = 'midpoint' needs a closed-form robot with a_i and l_i")
    names = {f.name for f in dataclasses.fields(params)}
    pairs = {f"l{name[1:]}": name for name in names if name[:1] == "a" and f"l{name[1:]}" in names}
    clash = sorted(set(explicit) & set(pairs))
    if clash:
        raise ConfigError(
            f"model.params.{clash[0]}: cannot be set together with model.com = 'midpoint' "
            "(which sets every l_i = a_i / 2)"
        )
    halves = {l_name: getattr(params, a_name) / 2 for l_name, a_name in pairs.items()}
    return dataclasses.replace(model, params=dataclasses.replace(params, **halves))  # type: ignore[type-var]


def _with_changes(model: Model, changes: tuple[TreeChangeConfig, ...]) -> Model:
    if not changes:
        return model
    from robustarm.models.tree.model import PinocchioModel
    from robustarm.models.tree.wrong_copy import ParameterChange, wrong_copy

    if not isinstance(model, PinocchioModel):
        raise ConfigError("model.changes: applies to rigid-body trees; use model.params here")
    expanded = []
    for i, change in enumerate(changes):
        targets = model.joint_names if change.target == "*" else (change.target,)
        for target in targets:
            try:
                expanded.append(
                    ParameterChange(target, change.quantity, change.operation, change.value)
                )
            except ValueError as exc:
                raise ConfigError(f"model.changes[{i}]: {exc}") from None
    try:
        return wrong_copy(model, expanded)
    except ValueError as exc:
        raise ConfigError(f"model.changes: {exc}") from None


def _with_payload(model: Model, mass: float, path: str) -> Model:
    if mass < 0:
        raise ConfigError(f"{path} = {mass!r}: expected a mass >= 0 [kg]")
    attach = getattr(model, "with_payload", None)
    if attach is None:
        if mass == 0:
            return model
        raise ConfigError(f"{path}: this robot's model does not support a tip payload")
    return attach(mass)


def _model_file(m: ModelConfig) -> ModelConfig:
    """[model] with ``file`` read: a URDF stays named by ``file``; a TOML file's [model] table
    is the start, every key set here (not at its default) overriding it."""
    if m.file is None or Path(m.file).suffix.lower() == ".urdf":
        return m
    path = Path(m.file)
    table = load_table(path).get("model")
    where = f"model.file {path}"
    base: ModelConfig = parse_section(ModelConfig, table, f"{where}: model")
    nested = base.file
    if nested is not None:
        if Path(nested).suffix.lower() != ".urdf":
            raise ConfigError(f"{where}: model.file = {nested!r}: expected a .urdf file here")
        nested = str((path.parent / nested).resolve()) if not Path(nested).is_absolute() else nested
    defaults = ModelConfig()
    mine = {
        f.name: getattr(m, f.name)
        for f in dataclasses.fields(m)
        if f.name != "file" and getattr(m, f.name) != getattr(defaults, f.name)
    }
    return dataclasses.replace(base, file=nested, **mine)


def _model_urdf(urdf: str, plant: Model) -> Model:
    """The controller's model from a URDF, in the plant's gravity (a URDF has none) and with
    the plant's tip frame where it has it."""
    from robustarm.models.tree.build import from_urdf

    tree = getattr(plant, "tree", None)
    gravity = tuple(np.asarray(tree.gravity.linear)) if tree is not None else (0.0, 0.0, -9.81)
    try:
        model = from_urdf(urdf, gravity=gravity)
    except ValueError as exc:
        raise ConfigError(f"model.file: {exc}") from None
    tip = getattr(plant, "tip_frame", "")
    if tip and model.tree.existFrame(tip):
        model = dataclasses.replace(model, tip_frame=tip)
    return model


def build_models(config: ExperimentConfig) -> tuple[Model, Model]:
    """The plant's true model and the controller's (possibly wrong) model."""
    plant, model, _ = build_model_set(config)
    return plant, model


_INERTIA_CHECKED: set[Any] = set()  # models (as values) that passed: a campaign's repeats


def _check_inertia(model: Model, path: str) -> None:
    """ConfigError unless B(q) is positive definite at three fixed configurations: a closed
    form whose link has no mass and no inertia (every parameter non-negative, yet no body)
    cannot be simulated, whatever family it comes from."""
    try:
        if model in _INERTIA_CHECKED:
            return
    except TypeError:  # a model holding objects (a Pinocchio tree): checked every time
        _inertia(model, path)
        return
    _inertia(model, path)
    if len(_INERTIA_CHECKED) > 4096:
        _INERTIA_CHECKED.clear()
    _INERTIA_CHECKED.add(model)


def _inertia(model: Model, path: str) -> None:
    for step in (0.0, 0.3, 0.7):
        q = np.full(model.n, step)
        eigenvalues = np.linalg.eigvalsh(np.asarray(model.mass_matrix(q), dtype=float))
        scale = max(1.0, float(np.abs(eigenvalues).max()))
        if not (np.all(np.isfinite(eigenvalues)) and eigenvalues.min() > 1e-12 * scale):
            raise ConfigError(
                f"{path}: the joint-space inertia B(q) is not positive definite at q = "
                f"{q.tolist()} (smallest eigenvalue {eigenvalues.min():.3g}): a link with no "
                "mass and no inertia, or a negative one"
            )


def build_model_set(config: ExperimentConfig) -> tuple[Model, Model, Model | None]:
    """The plant's model, the controller's model, and the plant's model after
    ``[plant.payload_change]`` (None without one): the same arm with the new payload."""
    p, m = config.plant, _model_file(config.model)
    if p.chain is not None:
        plant = _chain(p.chain)
    else:
        plant = _load(p.robot, p.urdf, p.locked_joints, p.tip_frame, "plant", p.balance_inertia)
    plant = _with_params(plant, p.params, "plant.params", p.robot)
    if m.file is not None:
        model = _model_urdf(m.file, plant)
    elif m.robot is None or m.robot == p.robot:
        model = plant  # the plant's parameters, then the model's differences
    else:
        model = _load(m.robot, None, (), "", "model")
    model = _with_params(model, m.params, "model.params", m.robot or p.robot)
    if m.com == "midpoint":
        model = _midpoints(model, m.params)
    model = _with_changes(model, m.changes)
    try:
        plant = dataclasses.replace(plant, joint_friction=_friction(p.friction, "plant.friction"))  # type: ignore[type-var]
        model = dataclasses.replace(model, joint_friction=_friction(m.friction, "model.friction"))  # type: ignore[type-var]
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    bare = plant  # without a payload: a tree's with_payload() adds to the one it carries
    plant = _with_payload(plant, p.payload, "plant.payload")
    model = _with_payload(model, p.payload if m.payload is None else m.payload, "model.payload")
    if model.n != plant.n:
        raise ConfigError(f"model.robot: has {model.n} joints, the plant {plant.n}")
    _check_inertia(plant, "plant")
    _check_inertia(model, "model")
    change = p.payload_change
    after = None
    if change is not None:
        after = _with_payload(bare, change.payload, "plant.payload_change.payload")
    return plant, model, after
