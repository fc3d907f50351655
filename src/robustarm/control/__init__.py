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
from robustarm.control.pd_gravity import PDGravity
from robustarm.control.pd_plus import PDPlus
from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho, RhoLaw
from robustarm.control.robust import RobustInverseDynamics, unit_vector_term
from robustarm.control.sliding_mode import SlidingMode
from robustarm.control.slotine_li import SlotineLi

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
    "PDGravity",
    "PDPlus",
    "RhoLaw",
    "RobustInverseDynamics",
    "SlidingMode",
    "SlotineLi",
    "error_system",
    "gain_bounds",
    "logged_signals",
    "lyapunov_matrix",
    "unit_vector_term",
]
