"""A serial chain of revolute and prismatic joints, described without any dynamics library.

Joint i's frame is placed in joint i−1's frame (the world frame for i = 1) at q = 0; the joint
then rotates about, or slides along, its ``axis`` expressed in its own frame. The bodies a joint
carries (its link, and the rotor of the next joint's motor, §2.1.1) are fixed in its frame.
:func:`robustarm.models.tree.build.from_chain` turns a :class:`BodyChain` into a model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from robustarm.models.bodies import Placement, RigidBody, Vector3

JointKind = Literal["revolute", "prismatic"]


@dataclass(frozen=True)
class ChainJoint:
    """One joint of a serial chain and the bodies it carries.

    name : unique joint name; kind : "revolute" [rad] or "prismatic" [m]; axis : (3,) unit
    vector in the joint's frame; placement : the joint frame in the parent joint's frame at
    q = 0; bodies : rigid bodies fixed in the joint frame.

    rotor_inertia I_m [kg·m²] and gear_ratio k_r [-] (rad/m for a prismatic joint) describe the
    joint's own motor. They enter as Pinocchio's armature k_r² I_m on the joint's diagonal entry
    of B (eq. 2.32 with the rotor spinning at k_r q̇_i only); the rotor's mass and its inertia
    about its axis belong to the body that carries the motor and go in that joint's ``bodies``.
    """

    name: str
    kind: JointKind
    axis: Vector3 = (0.0, 0.0, 1.0)
    placement: Placement = field(default_factory=Placement)
    bodies: tuple[RigidBody, ...] = ()
    rotor_inertia: float = 0.0
    gear_ratio: float = 0.0

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("a chain joint needs a non-empty name")
        if self.kind not in ("revolute", "prismatic"):
            raise ValueError(
                f"joint {self.name!r}: kind = {self.kind!r}: expected 'revolute' or 'prismatic'"
            )
        axis = np.asarray(self.axis, dtype=float)
        norm = float(np.linalg.norm(axis)) if axis.shape == (3,) else 0.0
        if not (np.isfinite(norm) and norm > 0):
            raise ValueError(f"joint {self.name!r}: axis = {self.axis!r}: expected a 3-vector ≠ 0")
        x, y, z = (float(v) for v in axis / norm)
        object.__setattr__(self, "axis", (x, y, z))
        object.__setattr__(self, "bodies", tuple(self.bodies))
        for name in ("rotor_inertia", "gear_ratio"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(
                    f"joint {self.name!r}: {name} = {value!r}: expected a finite value ≥ 0"
                )
            object.__setattr__(self, name, value)

    @property
    def armature(self) -> float:
        """k_r² I_m [kg·m² or kg]: the reflected rotor inertia on this joint."""
        return self.gear_ratio**2 * self.rotor_inertia


@dataclass(frozen=True)
class BodyChain:
    """A serial chain: joint i's parent is joint i−1.

    gravity : (3,) g_0 in the world frame [m/s²]; tip : placement of the frame ``"tip"`` in the
    last joint's frame (the end effector, for forward kinematics and payloads).
    """

    joints: tuple[ChainJoint, ...]
    gravity: Vector3 = (0.0, 0.0, -9.81)
    tip: Placement = field(default_factory=Placement)

    def __post_init__(self) -> None:
        object.__setattr__(self, "joints", tuple(self.joints))
        if not self.joints:
            raise ValueError("a chain needs at least one joint")
        names = [joint.name for joint in self.joints]
        if len(set(names)) != len(names):
            raise ValueError(f"joint names must be unique, got {names}")
        gravity = np.asarray(self.gravity, dtype=float)
        if gravity.shape != (3,) or not np.all(np.isfinite(gravity)):
            raise ValueError(f"gravity = {self.gravity!r}: expected 3 finite numbers [m/s²]")
        gx, gy, gz = (float(v) for v in gravity)
        object.__setattr__(self, "gravity", (gx, gy, gz))
