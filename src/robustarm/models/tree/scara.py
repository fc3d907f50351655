"""The SCARA of §4.1–4.2 as a Pinocchio rigid-body tree, the way the seed builds it in
Simscape: solids of uniform density placed as described in :mod:`robustarm.models.scara_geometry`.

``scara_tree(REAL)`` is the plant's tree, ``scara_tree(WRONG)`` the controller's.
"""

from __future__ import annotations

from robustarm.models.friction import Friction
from robustarm.models.scara_geometry import (
    JOINT_NAMES,
    REAL,
    ScaraGeometry,
    joint_placements,
    link_bodies,
    tip_placement,
)
from robustarm.models.tree.build import from_chain
from robustarm.models.tree.chain import BodyChain, ChainJoint, JointKind
from robustarm.models.tree.model import PinocchioModel

_KINDS: tuple[JointKind, ...] = ("revolute", "revolute", "prismatic", "revolute")


def scara_body_chain(geometry: ScaraGeometry = REAL, *, g: float = 9.81) -> BodyChain:
    """The RRPR chain: every joint axis along z, gravity g_0 = [0, 0, −g] [m/s²]."""
    joints = tuple(
        ChainJoint(name, kind, (0.0, 0.0, 1.0), placement, (body,))
        for name, kind, placement, body in zip(
            JOINT_NAMES, _KINDS, joint_placements(geometry), link_bodies(geometry), strict=True
        )
    )
    return BodyChain(joints, gravity=(0.0, 0.0, -g), tip=tip_placement(geometry))


def scara_tree(
    geometry: ScaraGeometry = REAL, *, g: float = 9.81, joint_friction: Friction | None = None
) -> PinocchioModel:
    """The SCARA of ``geometry`` as a Pinocchio model (tip frame ``"tip"``)."""
    return from_chain(scara_body_chain(geometry, g=g), joint_friction=joint_friction)
