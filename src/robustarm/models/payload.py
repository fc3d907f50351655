"""A payload (a point mass or a rigid body) fixed to a frame of a Pinocchio tree."""

from __future__ import annotations

from robustarm.models.bodies import Placement, RigidBody
from robustarm.models.errors import RobotDescriptionError
from robustarm.models.pinocchio_build import se3, spatial_inertia
from robustarm.models.pinocchio_model import PinocchioModel


def with_payload(
    model: PinocchioModel,
    frame: str,
    payload: RigidBody,
    *,
    placement: Placement | None = None,
    name: str = "payload",
) -> PinocchioModel:
    """A new model with ``payload`` rigidly fixed to ``frame``; ``model`` is left unchanged.

    The payload's centre of mass and inertia are expressed in a frame ``name`` placed at
    ``placement`` in ``frame`` (default: the frame itself). Its inertia is added to the joint
    that carries ``frame``, so B, C, g and U all see it (eq. 2.34, 2.38).
    """
    tree = model.pinocchio_model()
    if not tree.existFrame(frame):
        raise RobotDescriptionError(f"frame {frame!r} is not a frame of the tree")
    if tree.existFrame(name):
        raise RobotDescriptionError(f"the tree already has a frame named {name!r}")
    frame_id = tree.getFrameId(frame)
    parent = tree.frames[frame_id]
    # The payload frame in the joint frame: the named frame's placement, then the offset.
    in_joint = parent.placement * se3(placement or Placement())
    tree.appendBodyToJoint(parent.parentJoint, spatial_inertia(payload), in_joint)
    tree.addBodyFrame(name, parent.parentJoint, in_joint, frame_id)
    return PinocchioModel(tree, model.joint_friction, model.tip_frame)
