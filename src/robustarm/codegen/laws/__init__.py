"""One C emitter per control law; :func:`law_code` picks the controller's."""

from __future__ import annotations

from collections.abc import Callable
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

__all__ = ["EMITTERS", "HELPERS", "LawCode", "Signal", "law_code", "refuse_privileged"]


# Each law's C emitter, by the law's class: the one list of what export writes and the compiled
# engine runs (robustarm.fast.packing reads it). A new law's emitter joins it here.
EMITTERS: dict[type, Callable[[Any, int, bool], LawCode]] = {
    RobustInverseDynamics: lambda c, p, simulated: robust_code(c, simulated=simulated),
    ComputedTorque: lambda c, p, simulated: computed_torque_code(c),
    PDGravity: lambda c, p, simulated: pd_gravity_code(c),
    PIDGravity: lambda c, p, simulated: pid_gravity_code(c),
    PDPlus: lambda c, p, simulated: pd_plus_code(c),
    SlidingMode: lambda c, p, simulated: sliding_mode_code(c),
    SlotineLi: lambda c, p, simulated: slotine_li_code(c, p),
}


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
    for law, emit in EMITTERS.items():  # a subclass exports as its law (export's rule)
        if isinstance(controller, law):
            return emit(controller, regressor_size, simulated)
    raise ConfigError(f"controller: a {type(controller).__name__} cannot be exported")
