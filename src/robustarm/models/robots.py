"""The built-in robots, by name: what each is and where it comes from, and a loader.

Listing the robots needs nothing beyond numpy; loading one imports its family only then
(Pinocchio, and example-robot-data for the URDF robots).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

from robustarm.models.base import Model


@dataclass(frozen=True)
class RobotInfo:
    """A built-in robot: its registry name, number of joints and the source of its model."""

    name: str
    joints: int
    source: str
    description: str


def _two_link() -> Model:
    from robustarm.models.closed_form.two_link import TwoLinkArm

    return TwoLinkArm()


def _two_link_pinocchio() -> Model:
    from robustarm.models.tree.two_link import two_link_tree

    return two_link_tree()


def _scara(wrong: bool = False) -> Model:
    from robustarm.models.closed_form.scara import ScaraArm, params_from_geometry
    from robustarm.models.scara_geometry import REAL, WRONG

    return ScaraArm(params_from_geometry(WRONG if wrong else REAL))


def _scara_pinocchio(wrong: bool = False) -> Model:
    from robustarm.models.scara_geometry import REAL, WRONG
    from robustarm.models.tree.scara import scara_tree

    return scara_tree(WRONG if wrong else REAL)


def _two_link_lagrange() -> Model:
    from robustarm.models.closed_form.two_link import TwoLinkParams
    from robustarm.models.lagrange import LagrangianChain

    return LagrangianChain.two_link(TwoLinkParams())


def _scara_lagrange() -> Model:
    from robustarm.models.lagrange import LagrangianChain

    return LagrangianChain.scara()  # the real tree's parameters


def _example_robot_urdf(relative: str) -> str:
    """The path of a URDF shipped with example-robot-data (without loading its meshes, which
    ``example_robot_data.load`` does and which take most of its ~0.6 s)."""
    from example_robot_data import getModelPath

    return os.path.join(getModelPath(relative), relative)


def _panda() -> Model:
    from robustarm.models.tree.build import from_urdf

    return from_urdf(
        _example_robot_urdf("panda_description/urdf/panda.urdf"),
        locked_joints=("panda_finger_joint1", "panda_finger_joint2"),
        tip_frame="panda_hand_tcp",
    )


def _ur5() -> Model:
    from robustarm.models.tree.build import from_urdf

    return from_urdf(_example_robot_urdf("ur_description/urdf/ur5_robot.urdf"), tip_frame="tool0")


_ROBOTS: dict[str, tuple[RobotInfo, Callable[[], Model]]] = {
    info.name: (info, loader)
    for info, loader in (
        (RobotInfo("two_link", 2, "closed form, §2.2", "the seed's planar 2R arm"), _two_link),
        (
            RobotInfo("two_link_pinocchio", 2, "Pinocchio tree, §2.2", "the seed's 2R as a tree"),
            _two_link_pinocchio,
        ),
        (
            RobotInfo(
                "two_link_lagrange", 2, "Lagrangian chain, §2.1", "the seed's 2R as a DH chain"
            ),
            _two_link_lagrange,
        ),
        (
            RobotInfo("scara", 4, "closed form, §4.1", "the SCARA (RRPR), real tree geometry"),
            _scara,
        ),
        (
            RobotInfo("scara_wrong", 4, "closed form, §4.2", "the SCARA, wrong tree geometry"),
            lambda: _scara(wrong=True),
        ),
        (
            RobotInfo("scara_pinocchio", 4, "Pinocchio tree, §4.1", "the SCARA (RRPR), real tree"),
            _scara_pinocchio,
        ),
        (
            RobotInfo("scara_pinocchio_wrong", 4, "Pinocchio tree, §4.2", "the SCARA, wrong tree"),
            lambda: _scara_pinocchio(wrong=True),
        ),
        (
            RobotInfo(
                "scara_lagrange", 4, "Lagrangian chain, §2.1", "the SCARA as a DH chain, real tree"
            ),
            _scara_lagrange,
        ),
        (
            RobotInfo(
                "panda", 7, "URDF from example-robot-data", "Franka Emika Panda, fingers locked"
            ),
            _panda,
        ),
        (RobotInfo("ur5", 6, "URDF from example-robot-data", "Universal Robots UR5"), _ur5),
    )
}


def builtin_robots() -> dict[str, RobotInfo]:
    """Every built-in robot by name (a fresh dict; loads nothing)."""
    return {name: info for name, (info, _loader) in _ROBOTS.items()}


def load_robot(name: str) -> Model:
    """Build the built-in robot ``name`` (see :func:`builtin_robots`) with its default
    parameters and no friction."""
    if name not in _ROBOTS:
        raise ValueError(f"unknown robot {name!r}: expected one of {sorted(_ROBOTS)}")
    return _ROBOTS[name][1]()
