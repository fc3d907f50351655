"""Control laws: computed torque, the robust unit-vector law with its ρ variants, PD+."""

from robustarm.control.base import Controller, logged_signals
from robustarm.control.computed_torque import ComputedTorque
from robustarm.control.gains import (
    ConstantGain,
    Gain,
    NonlinearDerivativeGain,
    NonlinearProportionalGain,
    gain_bounds,
)
from robustarm.control.lyapunov import error_system, lyapunov_matrix
from robustarm.control.pd_plus import PDPlus
from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho, RhoLaw
from robustarm.control.robust import RobustInverseDynamics, unit_vector_term

__all__ = [
    "AdaptiveRho",
    "BoundRho",
    "ComputedTorque",
    "ConstantGain",
    "Controller",
    "FixedRho",
    "Gain",
    "NonlinearDerivativeGain",
    "NonlinearProportionalGain",
    "PDPlus",
    "RhoLaw",
    "RobustInverseDynamics",
    "error_system",
    "gain_bounds",
    "logged_signals",
    "lyapunov_matrix",
    "unit_vector_term",
]
