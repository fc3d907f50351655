"""Bounds and stability conditions of §3.2–3.3, evaluated for a plant/model pair."""

from robustarm.analysis.bounds import (
    ChristoffelBound,
    MismatchBounds,
    RobustRhoDesign,
    bound_rho,
    christoffel_bound,
    configuration_samples,
    mismatch_bounds,
    robust_rho_design,
    trajectory_bounds,
)
from robustarm.analysis.theorem1 import Theorem1Report, theorem1

__all__ = [
    "ChristoffelBound",
    "MismatchBounds",
    "RobustRhoDesign",
    "Theorem1Report",
    "bound_rho",
    "christoffel_bound",
    "configuration_samples",
    "mismatch_bounds",
    "robust_rho_design",
    "theorem1",
    "trajectory_bounds",
]
