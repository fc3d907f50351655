"""Control laws: computed torque and the robust unit-vector law with its ρ variants."""

from robustarm.control.base import Controller, logged_signals
from robustarm.control.computed_torque import ComputedTorque
from robustarm.control.lyapunov import error_system, lyapunov_matrix
from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho, RhoLaw
from robustarm.control.robust import RobustInverseDynamics, unit_vector_term

__all__ = [
    "AdaptiveRho",
    "BoundRho",
    "ComputedTorque",
    "Controller",
    "FixedRho",
    "RhoLaw",
    "RobustInverseDynamics",
    "error_system",
    "logged_signals",
    "lyapunov_matrix",
    "unit_vector_term",
]
