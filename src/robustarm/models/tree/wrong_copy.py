"""A "wrong copy" of a Pinocchio tree: the controller's model of §3.2.2 and §4.2, with some
inertial or geometric parameters scaled, offset or replaced.

The original model is never touched: the changes are applied to a fresh copy of its tree, and
the copy gets its own Data.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pinocchio as pin

from robustarm.models.bodies import check_inertia_tensor, satisfies_triangle
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.models.tree.model import PinocchioModel
from robustarm.models.tree.physics import check_mass_matrix
from robustarm.types import Array

Quantity = Literal["mass", "com", "inertia", "armature", "joint_xyz", "frame_xyz"]
Operation = Literal["scale", "offset", "replace"]

# The shape of each quantity; ``target`` names a joint for all but "frame_xyz" (a frame).
SHAPES: dict[str, tuple[int, ...]] = {
    "mass": (),  # m [kg] of the bodies the joint carries
    "com": (3,),  # their centre of mass in the joint frame [m]
    "inertia": (3, 3),  # their inertia tensor about that centre [kg·m²]
    "armature": (),  # k_r² I_m [kg·m² or kg]
    "joint_xyz": (3,),  # the joint frame's origin in its parent joint's frame [m]
    "frame_xyz": (3,),  # a frame's origin in its joint's frame [m] (e.g. the tip)
}


@dataclass(frozen=True)
class ParameterChange:
    """One change: ``new = old * value`` ("scale"), ``old + value`` ("offset") or ``value``
    ("replace"); ``value`` broadcasts to the quantity's shape (:data:`SHAPES`).

    Changing "mass" keeps the centre of mass and the inertia about it; to scale a whole body
    (as a density error would) scale "mass" and "inertia" together. Changing "joint_xyz" moves
    the joint and everything after it, not the bodies of the parent joint.
    """

    target: str
    quantity: Quantity
    operation: Operation
    value: float | tuple[float, ...] | tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        if self.quantity not in SHAPES:
            raise ValueError(f"quantity = {self.quantity!r}: expected one of {sorted(SHAPES)}")
        if self.operation not in ("scale", "offset", "replace"):
            raise ValueError(
                f"operation = {self.operation!r}: expected 'scale', 'offset' or 'replace'"
            )
        value = np.asarray(self.value, dtype=float)
        if not np.all(np.isfinite(value)):
            raise ValueError(f"{self.target} {self.quantity}: value {self.value!r} is not finite")
        try:
            np.broadcast_to(value, SHAPES[self.quantity])
        except ValueError:
            raise ValueError(
                f"{self.target} {self.quantity}: value {self.value!r} does not broadcast to "
                f"shape {SHAPES[self.quantity]}"
            ) from None

    def apply_to(self, old: Array) -> Array:
        """The changed value : the quantity's shape."""
        value = np.broadcast_to(np.asarray(self.value, dtype=float), SHAPES[self.quantity])
        if self.operation == "scale":
            return old * value
        if self.operation == "offset":
            return old + value
        return value.copy()


def _joint_id(tree: Any, name: str) -> int:
    if not tree.existJointName(name):
        raise RobotDescriptionError(f"no joint named {name!r}; joints: {list(tree.names)[1:]}")
    return int(tree.getJointId(name))


def _apply(tree: Any, change: ParameterChange) -> None:
    if change.quantity == "frame_xyz":
        if not tree.existFrame(change.target):
            raise RobotDescriptionError(f"no frame named {change.target!r}")
        frame_id = tree.getFrameId(change.target)
        frame = tree.frames[frame_id]
        old = frame.placement
        frame.placement = pin.SE3(old.rotation, change.apply_to(old.translation))
        tree.frames[frame_id] = frame
        return
    j = _joint_id(tree, change.target)
    if change.quantity == "joint_xyz":
        old = tree.jointPlacements[j]
        tree.jointPlacements[j] = pin.SE3(old.rotation, change.apply_to(old.translation))
    elif change.quantity == "armature":
        armature = np.array(tree.armature)
        armature[tree.joints[j].idx_v] = change.apply_to(armature[tree.joints[j].idx_v])
        if armature.min() < 0:
            raise ValueError(f"{change.target} armature: {armature.tolist()} has a negative entry")
        tree.armature = armature
    else:
        body = tree.inertias[j]
        mass, com, inertia = body.mass, np.array(body.lever), np.array(body.inertia)
        # A change may not make a body unphysical that was physical: keep the triangle
        # inequality where it held (a URDF's links), not where it never did (planar bodies).
        triangle = mass > 0 and satisfies_triangle(inertia)
        if change.quantity == "mass":
            mass = float(change.apply_to(np.asarray(mass)))
            if not mass >= 0:
                raise ValueError(f"{change.target} mass: {mass!r} is negative")
        elif change.quantity == "com":
            com = change.apply_to(com)
        else:
            inertia = change.apply_to(inertia)
            check_inertia_tensor(f"{change.target} inertia", inertia, triangle=triangle)
        tree.inertias[j] = pin.Inertia(mass, com, inertia)


def wrong_copy(model: PinocchioModel, changes: Sequence[ParameterChange]) -> PinocchioModel:
    """A new model with ``changes`` applied in order; ``model`` is left untouched.

    Example: ``wrong_copy(arm, [ParameterChange("joint2", "joint_xyz", "replace", (0.5, 0, 0))])``
    moves joint 2 to â1 = 0.5 m.
    """
    tree = model.pinocchio_model()
    for change in changes:
        _apply(tree, change)
    if changes:
        try:
            check_mass_matrix(tree)
        except RobotDescriptionError as error:
            raise ValueError(f"after [[model.changes]]: {error}") from None
    return PinocchioModel(tree, model.joint_friction, model.tip_frame)
