"""What the compiled loop takes: which plants and controllers, their packed parameters, or why not.

A plant and a controller are *supported* when the C generator (:mod:`robustarm.codegen`) writes
both: the plant's model a closed form (:class:`~robustarm.models.TwoLinkArm`,
:class:`~robustarm.models.closed_form.scara.ScaraArm`), a Lagrangian chain or a Pinocchio tree of
revolute and prismatic joints, with its friction; the controller one of the laws ``export``
writes — computed torque, the robust law (every ρ law, ε, V̇ source: the plant's acceleration
too, which only a simulated loop can give), PD+ and its gains, PD + gravity, PID + gravity,
sliding mode, Slotine–Li — on a model of those families. Exact types are required: a subclass
may change the arithmetic, so it takes the reference loop. The real-arm conditions (sensors, the
delay, actuator limits, a disturbance, a payload change) are constants of the compiled loop
(:mod:`.conditions`).

A model's *packed parameters* are the numbers a batch may vary per run: a closed form's theta,
a packed tree (:func:`~robustarm.models.tree.recursions.tree_pack.pack_tree`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from robustarm.control.base import Controller
from robustarm.plant import Plant
from robustarm.types import Array

Engine = Literal["auto", "compiled", "reference"]
ENGINES: tuple[Engine, ...] = ("auto", "compiled", "reference")


@dataclass(frozen=True)
class PackedModel:
    """A model's family (its class), packed parameters theta (P,) and friction."""

    family: type
    theta: Array
    fv: Array
    fs: Array

    @property
    def is_tree(self) -> bool:
        return self.family.__name__ == "PinocchioModel"


def _friction_arrays(model: Any, n: int) -> tuple[Array, Array]:
    friction = model.joint_friction
    fv = np.array(friction.viscous, dtype=float) if friction.viscous else np.zeros(n)
    fs = np.array(friction.coulomb, dtype=float) if friction.coulomb else np.zeros(n)
    return fv, fs


def pack_model(model: Any) -> PackedModel | str:
    """The packed model, or why the compiled loop has no form of it."""
    from robustarm.models.closed_form.scara import ScaraArm
    from robustarm.models.closed_form.two_link import TwoLinkArm
    from robustarm.models.lagrange import LagrangianChain

    theta: Any
    if type(model) in (TwoLinkArm, ScaraArm):
        theta = model.theta
    elif isinstance(model, LagrangianChain):
        theta = np.zeros(0)
    elif type(model).__name__ == "PinocchioModel":
        from robustarm.models.tree.model import PinocchioModel
        from robustarm.models.tree.recursions.tree_pack import pack_tree

        if type(model) is not PinocchioModel:
            return f"no compiled form of the model {type(model).__name__}"
        theta = pack_tree(model.tree)
        if isinstance(theta, str):
            return f"the Pinocchio tree: {theta}"
    else:
        return f"no compiled form of the model {type(model).__name__}"
    fv, fs = _friction_arrays(model, model.n)
    return PackedModel(type(model), np.ascontiguousarray(theta, dtype=float), fv, fs)


def run_time_entries(packed: PackedModel) -> tuple[int, ...]:
    """The plant's packed entries every run reads at run time instead of folding them into its
    loop's C: a closed form's parameters, a tree's inertias and armatures. A tree's structure
    (parents, joint types, axes, placements) stays folded, so that its taped recursions skip
    the zeros of aligned axes and plain placements. One build then serves every plant of a
    family's shape: a single run's, a batch's, a test suite's many arms (about a third of its
    builds had differed only in a plant's numbers)."""
    if packed.is_tree:
        from robustarm.models.tree.recursions.spatial import H_ARMATURE, H_INERTIA, H_N

        header = packed.theta
        return tuple(range(int(header[H_INERTIA]), int(header[H_ARMATURE]) + int(header[H_N])))
    return tuple(range(packed.theta.size))


def law_without_c(controller: Controller) -> str | None:
    """Why ``controller``'s law has no C (hand-written or taped from its Python), or None."""
    from robustarm.codegen.laws import no_c

    return no_c(controller)


@dataclass(frozen=True)
class Prepared:
    """A supported plant and controller: the plant's packed model and the controller's."""

    plant: PackedModel
    model: PackedModel
    controller: Any


def _no_compiler() -> str | None:
    """Why no loop can be built (no C compiler), or None."""
    from robustarm.fast import toolchain

    try:
        toolchain.compiler()
    except toolchain.CompilerMissingError as missing:
        return str(missing)
    return None


def _controller(controller: Controller, n: int) -> PackedModel | str:
    """The controller's packed model where its law has C and its model fits n joints, else why
    not (for both the compiled loop's plants: robustarm's and MuJoCo's)."""
    missing = law_without_c(controller)
    if missing is not None:
        return missing
    packed = pack_model(getattr(controller, "model", None))
    if isinstance(packed, str):
        return f"the controller's model: {packed}"
    if packed.fv.shape != (n,):
        return "the controller's model and the plant have different numbers of joints"
    return packed


def prepare(plant: Plant, controller: Controller) -> Prepared | str:
    """The packed plant and controller models for the compiled loop, or why there are none."""
    missing = _no_compiler()
    if missing is not None:
        return missing
    if type(plant) is not Plant:
        return f"no compiled form of the plant {type(plant).__name__}"
    if plant.engine is not None:
        return "a MuJoCo plant: see mujoco_support"
    model = pack_model(plant.model)
    if isinstance(model, str):
        return f"the plant's model: {model}"
    packed = _controller(controller, model.fv.shape[0])
    if isinstance(packed, str):
        return packed
    change = plant.payload_change
    if change is not None:
        after = pack_model(change.model)
        if isinstance(after, str):
            return f"the plant after its payload change: {after}"
    return Prepared(model, packed, controller)


def mujoco_support(plant: Plant, controller: Controller) -> str | None:
    """None when a MuJoCo plant can be driven by the compiled loop (MuJoCo's mj_step called from
    the C, the law's exported C), else why not: the reference loop drives it then."""
    missing = _no_compiler()
    if missing is not None:
        return missing
    if type(plant) is not Plant or plant.engine is None:
        return "not a MuJoCo plant"
    if getattr(controller, "needs_plant_acceleration", False):
        return "V̇ from the plant's acceleration (the reference loop asks MuJoCo for it)"
    if plant.payload_change is not None:
        return "a payload change"
    packed = _controller(controller, plant.n)
    return packed if isinstance(packed, str) else None


def compiled_support(plant: Plant, controller: Controller) -> str | None:
    """None when ``simulate`` can run this plant and controller compiled, else the reason."""
    packed = prepare(plant, controller)
    return packed if isinstance(packed, str) else None


__all__ = [
    "ENGINES",
    "Engine",
    "PackedModel",
    "Prepared",
    "compiled_support",
    "mujoco_support",
    "pack_model",
    "prepare",
    "run_time_entries",
]
