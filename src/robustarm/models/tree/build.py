"""Build :class:`~robustarm.models.tree.model.PinocchioModel` trees from a URDF file, a
URDF string or a programmatic :class:`~robustarm.models.tree.chain.BodyChain`."""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from robustarm.models.bodies import Vector3
from robustarm.models.friction import Friction
from robustarm.models.tree.chain import BodyChain, ChainJoint
from robustarm.models.tree.convert import se3, spatial_inertia
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.models.tree.model import PinocchioModel
from robustarm.models.tree.physics import (
    CheckedUrdf,
    Inconsistent,
    InconsistentInertia,
    check_mass_matrix,
    check_urdf_source,
)


@contextlib.contextmanager
def _native_stderr_silenced() -> Iterator[None]:
    """Silence file descriptor 2 for a call into urdfdom, which logs its parse errors in C++
    before Pinocchio raises; the exception's message says what was wrong, once."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _parse_urdf(
    source: str | os.PathLike[str] | CheckedUrdf, inconsistent: Inconsistent
) -> tuple[Any, str]:
    """Parse a URDF file path or an XML string; return the tree and the name to report. A file
    is read once (bounded, checked) and Pinocchio parses that text, not the path again."""
    checked = check_urdf_source(source, inconsistent)
    origin, xml = checked.origin, checked.xml
    try:
        with _native_stderr_silenced():
            return pin.buildModelFromXML(xml), origin
    except (ValueError, RuntimeError) as error:
        raise RobotDescriptionError(f"{origin}: not a valid URDF model ({error})") from None


def from_urdf(
    source: str | os.PathLike[str] | CheckedUrdf,
    *,
    inconsistent: Inconsistent = "refuse",
    locked_joints: Sequence[str] = (),
    gravity: Vector3 = (0.0, 0.0, -9.81),
    joint_friction: Friction | None = None,
    tip_frame: str = "",
) -> PinocchioModel:
    """A tree from a URDF file (a path) or a URDF document (a string starting with ``<``).

    locked_joints : joints frozen at q = 0 and removed (``pinocchio.buildReducedModel``), e.g. a
    gripper's fingers; gravity : g_0 in the world frame [m/s²]; tip_frame : see
    :class:`PinocchioModel`; inconsistent : what to do with a link's inertia that no rigid body
    has (refuse, warn, balance: :mod:`~robustarm.models.tree.physics`). Raises
    :class:`RobotDescriptionError` naming the file for a missing or malformed file, an unknown
    locked joint or an unsupported joint type.
    """
    tree, origin = _parse_urdf(source, inconsistent)
    if locked_joints:
        unknown = [name for name in locked_joints if not tree.existJointName(name)]
        if unknown:
            raise RobotDescriptionError(f"{origin}: no joints named {unknown} to lock")
        ids = [tree.getJointId(name) for name in locked_joints]
        tree = pin.buildReducedModel(tree, ids, pin.neutral(tree))
    tree.gravity = pin.Motion(np.array(gravity, dtype=float), np.zeros(3))
    try:
        check_mass_matrix(tree)
    except RobotDescriptionError as error:
        if inconsistent != "warn":
            raise RobotDescriptionError(f"{origin}: {error}") from None
        # a start model (identify's) may be as wrong as this: the fit is the answer, and the
        # fitted model and every plant are checked for a positive definite B(q) themselves
        warnings.warn(f"{origin}: {error}", InconsistentInertia, stacklevel=2)
    try:
        return PinocchioModel(tree, joint_friction or Friction(), tip_frame)
    except RobotDescriptionError as error:  # e.g. a joint type robustarm does not model
        raise RobotDescriptionError(f"{origin}: {error}") from None


def _joint_model(joint: ChainJoint) -> Any:
    axis = np.array(joint.axis)
    # The axis-aligned joint types are cheaper in Pinocchio than the general ones.
    aligned = {
        ("revolute", 0): pin.JointModelRX,
        ("revolute", 1): pin.JointModelRY,
        ("revolute", 2): pin.JointModelRZ,
        ("prismatic", 0): pin.JointModelPX,
        ("prismatic", 1): pin.JointModelPY,
        ("prismatic", 2): pin.JointModelPZ,
    }
    for k in range(3):
        if axis[k] == 1.0:
            return aligned[(joint.kind, k)]()
    if joint.kind == "revolute":
        return pin.JointModelRevoluteUnaligned(axis)
    return pin.JointModelPrismaticUnaligned(axis)


def from_chain(chain: BodyChain, *, joint_friction: Friction | None = None) -> PinocchioModel:
    """A tree from a serial :class:`BodyChain`; its frames are the joints, one body frame
    ``"<joint>_link"`` per joint and ``"tip"`` (the tip frame)."""
    tree = pin.Model()
    tree.name = "chain"
    parent, frame = 0, 0
    rotor_inertia, gear_ratio = [], []
    for joint in chain.joints:
        parent = tree.addJoint(parent, _joint_model(joint), se3(joint.placement), joint.name)
        frame = tree.addJointFrame(parent, frame)
        for body in joint.bodies:
            tree.appendBodyToJoint(parent, spatial_inertia(body), pin.SE3.Identity())
        frame = tree.addBodyFrame(f"{joint.name}_link", parent, pin.SE3.Identity(), frame)
        rotor_inertia.append(joint.rotor_inertia)
        gear_ratio.append(joint.gear_ratio)
    tree.addFrame(pin.Frame("tip", parent, frame, se3(chain.tip), pin.FrameType.OP_FRAME))
    # Pinocchio's dynamics read only the armature; the rotor data is kept for the record.
    tree.rotorInertia = np.array(rotor_inertia)
    tree.rotorGearRatio = np.array(gear_ratio)
    tree.armature = tree.rotorInertia * tree.rotorGearRatio**2
    tree.gravity = pin.Motion(np.array(chain.gravity), np.zeros(3))
    check_mass_matrix(tree)
    return PinocchioModel(tree, joint_friction or Friction(), "tip")
