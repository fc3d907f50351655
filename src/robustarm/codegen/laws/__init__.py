"""Each control law's C: taped from the law's Python (:mod:`.traced`), or, for the laws whose
Python is not straight arithmetic, a hand-written emitter; :func:`law_code` picks."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from robustarm.codegen.laws.common import HELPERS, LawCode, Signal
from robustarm.codegen.laws.computed_torque import computed_torque_code
from robustarm.codegen.laws.pd import pd_plus_code
from robustarm.codegen.laws.robust import refuse_privileged, robust_code
from robustarm.codegen.laws.sliding import slotine_li_code
from robustarm.codegen.laws.traced import traced_code, traced_key
from robustarm.control import (
    ComputedTorque,
    PDPlus,
    RobustInverseDynamics,
    SlotineLi,
)
from robustarm.resources import ConfigError

__all__ = ["EMITTERS", "HELPERS", "LawCode", "Signal", "law_code", "no_c", "refuse_privileged"]


# The hand-written emitters, by the law's class. Every other law is taped from its Python
# (traced_code): a new law written as straight arithmetic needs no line here.
EMITTERS: dict[type, Callable[[Any, int, bool], LawCode]] = {
    RobustInverseDynamics: lambda c, p, simulated: robust_code(c, simulated=simulated),
    ComputedTorque: lambda c, p, simulated: computed_torque_code(c),
    PDPlus: lambda c, p, simulated: pd_plus_code(c),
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
    return traced_code(controller)


def no_c(controller: Any) -> str | None:
    """Why the compiled loop has no C of ``controller``'s law (exact types: a subclass of a
    hand-emitted law may change the arithmetic), or None."""
    if type(controller) in EMITTERS:
        return None
    if any(isinstance(controller, law) for law in EMITTERS):
        return f"no compiled form of the controller {type(controller).__name__}"
    key = traced_key(controller)
    if key is not None and key in _TAPED:
        return _TAPED[key]
    try:
        traced_code(controller)
        reason = None
    except ConfigError as stopped:
        reason = str(stopped)
    if key is not None:
        _TAPED[key] = reason
    return reason


# Whether a law tapes depends on its class and its fields' kinds, not on its numbers (those are
# recorded values on the tape): once per key, not once per run of a campaign.
_TAPED: dict[Any, str | None] = {}
