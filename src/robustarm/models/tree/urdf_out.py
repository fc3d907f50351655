"""A Pinocchio tree written out as a URDF document: what an identified tree is saved as.

One link per joint carries that joint's body (Pinocchio's inertia, which already merges every
body fixed to the joint: locked fingers, flanges); the joints keep their placements, axes and
limits; the tip frame becomes a massless link on a fixed joint so a payload finds it. Visual
and collision geometry are not written (the dynamics do not use them), nor the armature, which
URDF has no tag for (``robustarm identify`` writes it as ``[[model.changes]]``).
"""

from __future__ import annotations

from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.models.tree.model import PinocchioModel

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}
_BIG = 1e9  # a URDF limit must be a number; Pinocchio's "none" is 1.8e308


def _numbers(values: Any) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def _kind_and_axis(joint: Any) -> tuple[str, tuple[float, ...]]:
    name = joint.shortname()
    for prefix, kind in (("JointModelR", "revolute"), ("JointModelP", "prismatic")):
        if name.startswith(prefix):
            tail = name[len(prefix) :]
            if tail in _AXES:
                return kind, _AXES[tail]
            if "Unaligned" in tail:
                return kind, tuple(np.asarray(joint.extract().axis, dtype=float))
    raise RobotDescriptionError(f"joint type {name}: cannot be written as a URDF joint")


def _origin(placement: Any) -> str:
    xyz = _numbers(placement.translation)
    rpy = _numbers(pin.rpy.matrixToRpy(placement.rotation))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def _inertial(inertia: Any) -> str:
    J = np.asarray(inertia.inertia)  # about the centre of mass, in the joint frame's axes
    return (
        f'<inertial><origin xyz="{_numbers(inertia.lever)}" rpy="0 0 0"/>'
        f'<mass value="{float(inertia.mass):.17g}"/>'
        f'<inertia ixx="{J[0, 0]:.17g}" ixy="{J[0, 1]:.17g}" ixz="{J[0, 2]:.17g}" '
        f'iyy="{J[1, 1]:.17g}" iyz="{J[1, 2]:.17g}" izz="{J[2, 2]:.17g}"/></inertial>'
    )


def tree_urdf(model: PinocchioModel, name: str = "identified") -> str:
    """The URDF document of ``model``'s tree (joints, placements, limits, inertias, tip)."""
    tree = model.tree
    link = {0: "base"}
    lines = ['<?xml version="1.0"?>', f"<robot name={quoteattr(name)}>", '  <link name="base"/>']
    for j in range(1, tree.njoints):
        joint_name = str(tree.names[j])
        link[j] = f"{joint_name}_body"
        kind, axis = _kind_and_axis(tree.joints[j])
        iq = tree.joints[j].idx_q
        lower, upper = np.clip(
            [tree.lowerPositionLimit[iq], tree.upperPositionLimit[iq]], -_BIG, _BIG
        )
        effort = min(float(tree.effortLimit[j - 1]), _BIG)
        velocity = min(float(tree.velocityLimit[j - 1]), _BIG)
        lines += [
            f"  <link name={quoteattr(link[j])}>{_inertial(tree.inertias[j])}</link>",
            f"  <joint name={quoteattr(joint_name)} type={quoteattr(kind)}>",
            f"    <parent link={quoteattr(link[tree.parents[j]])}/>"
            f"<child link={quoteattr(link[j])}/>",
            f'    {_origin(tree.jointPlacements[j])}<axis xyz="{_numbers(axis)}"/>',
            f'    <limit lower="{lower:.17g}" upper="{upper:.17g}" effort="{effort:.17g}" '
            f'velocity="{velocity:.17g}"/>',
            "  </joint>",
        ]
    tip = tree.frames[tree.getFrameId(model.tip_frame)]
    if model.tip_frame not in link.values():
        lines += [
            f"  <link name={quoteattr(model.tip_frame)}/>",
            f'  <joint name={quoteattr(model.tip_frame + "_fixed")} type="fixed">',
            f"    <parent link={quoteattr(link[tip.parentJoint])}/>"
            f"<child link={quoteattr(model.tip_frame)}/>",
            f"    {_origin(tip.placement)}",
            "  </joint>",
        ]
    lines.append("</robot>")
    return "\n".join(lines) + "\n"
