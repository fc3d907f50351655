"""Manipulator models: the interface, shared dynamics functions and the robot families."""

from robustarm.models.base import (
    Model,
    bias_forces,
    christoffel_coriolis,
    forward_dynamics,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix_rate,
    total_energy,
)
from robustarm.models.friction import Friction
from robustarm.models.two_link import TwoLinkArm, TwoLinkParams

__all__ = [
    "Friction",
    "Model",
    "TwoLinkArm",
    "TwoLinkParams",
    "bias_forces",
    "christoffel_coriolis",
    "forward_dynamics",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix_rate",
    "total_energy",
]
