"""A built controller as its C library: the law's emitter over its model's (one door for both
``robustarm export`` and the compiled loop, so the two hold the same text)."""

from __future__ import annotations

from typing import Any

from robustarm.codegen.families import model_code
from robustarm.codegen.laws import law_code, refuse_privileged
from robustarm.codegen.source import Library, Provenance, c_prefix, library
from robustarm.control import RobustInverseDynamics, SlotineLi


def controller_library(
    controller: Any, prefix: str, origin: Provenance, *, simulated: bool = False
) -> Library:
    """``controller`` (a built law on its model) as C; ConfigError for what cannot be exported.

    ``simulated``: for the compiled loop, where the robust law may read the plant's true q̈
    (a privileged signal: such a library is never exported)."""
    if isinstance(controller, RobustInverseDynamics) and not simulated:
        refuse_privileged(controller)  # before the model's C is derived
    needs_regressor = isinstance(controller, SlotineLi)
    model = model_code(getattr(controller, "model", None), regressor=needs_regressor)
    law = law_code(controller, model.regressor_size, simulated=simulated)
    return library(c_prefix(prefix), law, model, origin)


__all__ = ["controller_library"]
