"""Which emitter writes the controller's model: one per model family."""

from __future__ import annotations

import sys
from typing import Any

from robustarm.codegen.closed_form_c import closed_form_code
from robustarm.codegen.lagrange_c import lagrange_code
from robustarm.codegen.model_c import ModelCode
from robustarm.models.closed_form.assemble import PackedKernelMethods
from robustarm.models.lagrange import LagrangianChain
from robustarm.resources import ConfigError


def model_code(model: Any, *, regressor: bool = False) -> ModelCode:
    """The C of the controller's model, or ConfigError naming the families export knows."""
    if isinstance(model, PackedKernelMethods):
        return closed_form_code(model, regressor=regressor)
    if isinstance(model, LagrangianChain):
        return lagrange_code(model, regressor=regressor)
    trees = sys.modules.get("robustarm.models.tree.model")  # loaded where a tree was built
    if trees is not None and isinstance(model, trees.PinocchioModel):
        from robustarm.codegen.tree_c import tree_code

        return tree_code(model, regressor=regressor)
    raise ConfigError(
        f"model: a {type(model).__name__} cannot be exported: expected a closed-form arm "
        "(two_link, scara), a Lagrangian chain or a rigid-body tree"
    )
