"""One C emitter per control law; :func:`law_code` picks the controller's."""

from __future__ import annotations

from typing import Any

from robustarm.codegen.laws.common import HELPERS, LawCode, Signal
from robustarm.codegen.laws.computed_torque import computed_torque_code
from robustarm.codegen.laws.pd import pd_gravity_code, pd_plus_code, pid_gravity_code
from robustarm.codegen.laws.robust import refuse_privileged, robust_code
from robustarm.codegen.laws.sliding import sliding_mode_code, slotine_li_code
from robustarm.control import (
    ComputedTorque,
    PDGravity,
    PDPlus,
    RobustInverseDynamics,
    SlidingMode,
    SlotineLi,
)
from robustarm.control.pid import PIDGravity
from robustarm.resources import ConfigError

__all__ = ["HELPERS", "LawCode", "Signal", "law_code", "refuse_privileged"]


def law_code(controller: Any, regressor_size: int = 0, *, simulated: bool = False) -> LawCode:
    """The C of ``controller``'s law; ConfigError (one line) for what export cannot write.

    ``simulated``: for the compiled loop, which can also give the robust law the plant's true
    acceleration (a privileged signal ``export`` refuses)."""
    if getattr(controller, "needs_plant_acceleration", False) and not isinstance(
        controller, RobustInverseDynamics
    ):
        raise ConfigError(
            f"controller: {type(controller).__name__} reads the plant's true acceleration, a "
            "privileged simulation signal no robot has"
        )
    match controller:
        case RobustInverseDynamics():
            return robust_code(controller, simulated=simulated)
        case ComputedTorque():
            return computed_torque_code(controller)
        case PDGravity():
            return pd_gravity_code(controller)
        case PIDGravity():
            return pid_gravity_code(controller)
        case PDPlus():
            return pd_plus_code(controller)
        case SlidingMode():
            return sliding_mode_code(controller)
        case SlotineLi():
            return slotine_li_code(controller, regressor_size)
    raise ConfigError(f"controller: a {type(controller).__name__} cannot be exported")
