"""robustarm's bodies and placements as Pinocchio's objects (SE3, Inertia)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from robustarm.models.bodies import Placement, RigidBody


def se3(placement: Placement) -> Any:
    """The ``pinocchio.SE3`` of a :class:`Placement`."""
    rotation = pin.rpy.rpyToMatrix(*placement.rpy)
    return pin.SE3(rotation, np.array(placement.xyz))


def spatial_inertia(body: RigidBody) -> Any:
    """The ``pinocchio.Inertia`` of a body (mass, centre of mass, inertia about the centre)."""
    return pin.Inertia(body.mass, np.array(body.com), body.inertia_matrix())
