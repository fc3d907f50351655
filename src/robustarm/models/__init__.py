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
from robustarm.models.closed_form.two_link import TwoLinkArm, TwoLinkParams
from robustarm.models.friction import Friction
from robustarm.models.lagrange import LagrangianChain
from robustarm.models.lagrange.dh_chain import DHChain, DHJoint, Link, Rotor
from robustarm.models.robots import builtin_robots, load_robot

__all__ = [
    "DHChain",
    "DHJoint",
    "Friction",
    "LagrangianChain",
    "Link",
    "Model",
    "Rotor",
    "TwoLinkArm",
    "TwoLinkParams",
    "bias_forces",
    "builtin_robots",
    "christoffel_coriolis",
    "forward_dynamics",
    "inverse_dynamics",
    "kinetic_energy",
    "load_robot",
    "mass_matrix_rate",
    "total_energy",
]
