"""A rigid-body tree as MuJoCo's MJCF: the same bodies, placements, inertias and joints, for
MuJoCo's own compiler, dynamics and integrator (an independent plant).

Each Pinocchio joint becomes a body placed in its parent's frame by the joint's placement
(``pos``, ``quat`` w x y z), carrying the joint (``hinge`` or ``slide`` along its axis) and the
body's inertia (mass, centre of mass and the full inertia tensor about it, in the body frame;
Pinocchio has already lumped the URDF's fixed links into their parent). Joint damping [N·m·s/rad],
dry friction (``frictionloss`` [N·m]) and armature [kg·m²] come from the caller (the experiment);
the tree's own armature is added to the latter. Contacts are off: the bodies have no geometry.
The torque reaches the joints as generalised forces (``qfrc_applied``), one per joint, held over
the control period by the caller.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from robustarm.resources import ConfigError

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _number(x: float) -> str:
    return repr(float(x))


def _name(text: str) -> str:
    """A name from the tree (a URDF's) as an XML attribute value, quoted and escaped."""
    from xml.sax.saxutils import quoteattr

    return quoteattr(str(text))


def _joint(joint: Any) -> tuple[str, tuple[float, float, float]]:
    name = joint.shortname()
    if name in ("JointModelRX", "JointModelRY", "JointModelRZ"):
        return "hinge", _AXES[name[-1]]
    if name in ("JointModelPX", "JointModelPY", "JointModelPZ"):
        return "slide", _AXES[name[-1]]
    if name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        axis = tuple(float(v) for v in np.asarray(joint.extract().axis).ravel())
        return ("hinge" if "Revolute" in name else "slide"), (axis[0], axis[1], axis[2])
    raise ConfigError(
        f"plant.engine = 'mujoco': a {name} joint has no MJCF form here (expected revolute or "
        "prismatic joints)"
    )


# MuJoCo's compiler wants every principal moment of a body positive; a thin rod's (the seed's
# links: 0 about their own axis) or a point mass's zero moments are raised to this [kg·m²],
# which no joint of those arms feels (it rotates the rod about itself).
MOMENT_FLOOR = 1e-9


def _positive(inertia: Any) -> Any:
    """``inertia`` with its principal moments below MOMENT_FLOOR raised to it (same axes)."""
    moments, axes = np.linalg.eigh(inertia)
    if moments.min() >= MOMENT_FLOOR:
        return inertia
    return (axes * np.maximum(moments, MOMENT_FLOOR)) @ axes.T


def _quaternion(R: Any) -> str:
    import pinocchio as pin

    q = pin.Quaternion(np.asarray(R)).coeffs()  # x y z w
    return " ".join(_number(v) for v in (q[3], q[0], q[1], q[2]))


def joint_values(n: int, **given: Sequence[float]) -> dict[str, tuple[float, ...]]:
    """Each of [plant.mujoco]'s per-joint lists checked (finite, >= 0, n of them; empty: 0)."""
    out = {}
    for key, raw in given.items():
        values = tuple(float(v) for v in raw)
        if not all(np.isfinite(v) and v >= 0 for v in values):
            raise ConfigError(
                f"plant.mujoco.{key} = {list(values)}: expected finite values >= 0, one per joint"
            )
        if values and len(values) != n:
            raise ConfigError(
                f"plant.mujoco.{key} has {len(values)} values: expected {n}, one per joint"
            )
        out[key] = values or (0.0,) * n
    return out


def urdf_for_mujoco(xml: str, *, balance: bool) -> str:
    """A checked URDF's text for MuJoCo's own URDF parser: its kinematics and inertials as
    written, its visual and collision geometry dropped (contacts are off, and MuJoCo would need
    the meshes), and a <mujoco><compiler> that keeps the inertials (``balanceinertia`` where
    the user asked for the repair: MuJoCo then also balances a link robustarm leaves alone,
    e.g. a base welded to the world)."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(xml)
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for old in root.findall("mujoco"):
        root.remove(old)
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", angle="radian", fusestatic="true",
                  inertiafromgeom="false", discardvisual="true",
                  balanceinertia="true" if balance else "false")  # fmt: skip
    return ET.tostring(root, encoding="unicode")


def tree_mjcf(
    model: Any,
    *,
    damping: Sequence[float] = (),
    frictionloss: Sequence[float] = (),
    armature: Sequence[float] = (),
    timestep: float = 1e-3,
) -> str:
    """The MJCF text of ``model`` (a :class:`~robustarm.models.tree.model.PinocchioModel`),
    integrated by RK4 at ``timestep`` [s]; per-joint damping, frictionloss, armature (empty:
    0)."""
    tree = model.tree
    n = int(tree.nv)
    if tree.nq != n or tree.njoints - 1 != n:
        raise ConfigError("plant.engine = 'mujoco': only trees of one-degree-of-freedom joints")
    per_joint = joint_values(n, damping=damping, frictionloss=frictionloss, armature=armature)
    children: dict[int, list[int]] = {}
    for j in range(1, tree.njoints):
        children.setdefault(int(tree.parents[j]), []).append(j)

    def body(j: int, depth: int) -> list[str]:
        pad = "  " * depth
        placement = tree.jointPlacements[j]
        kind, axis = _joint(tree.joints[j])
        inertia = tree.inertias[j]
        J = np.asarray(inertia.inertia)  # about the centre of mass, body frame
        i = j - 1
        arm = per_joint["armature"][i] + float(tree.armature[i])
        lines = [
            f"{pad}<body name={_name(tree.names[j])} "
            f'pos="{" ".join(map(_number, placement.translation))}" '
            f'quat="{_quaternion(placement.rotation)}">',
            f'{pad}  <joint name={_name(tree.names[j])} type="{kind}" '
            f'axis="{" ".join(map(_number, axis))}" damping="{_number(per_joint["damping"][i])}"'
            f' frictionloss="{_number(per_joint["frictionloss"][i])}" armature="{_number(arm)}"'
            ' limited="false"/>',
        ]
        if inertia.mass > 0:
            J = _positive(J)
            full = (J[0, 0], J[1, 1], J[2, 2], J[0, 1], J[0, 2], J[1, 2])
            lines.append(
                f'{pad}  <inertial pos="{" ".join(map(_number, inertia.lever))}" '
                f'mass="{_number(inertia.mass)}" fullinertia="{" ".join(map(_number, full))}"/>'
            )
        for child in children.get(j, []):
            lines += body(child, depth + 1)
        lines.append(f"{pad}</body>")
        return lines

    worldbody = [line for root in children.get(0, []) for line in body(root, 2)]
    gravity = " ".join(_number(v) for v in tree.gravity.linear)
    return "\n".join([
        '<mujoco model="robustarm plant">',
        '  <compiler angle="radian" inertiafromgeom="false" balanceinertia="false"/>',
        f'  <option timestep="{_number(timestep)}" integrator="RK4" gravity="{gravity}">',
        '    <flag contact="disable"/>',
        "  </option>",
        "  <worldbody>",
        *worldbody,
        "  </worldbody>",
        "</mujoco>",
    ])  # fmt: skip


__all__ = ["joint_values", "tree_mjcf", "urdf_for_mujoco"]
