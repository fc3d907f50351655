"""A closed-form arm's B, C, g (and Y) as C: its own kernels run on sympy symbols.

The parameters stay symbols ``P_<name>`` (baked in as ``static const double``), so the C reads
like eq. 2.69; the joint variables are ``q_i``, ``dq_i``, ``ddq_i`` (0-based, as the arrays).
"""

from __future__ import annotations

import numpy as np
import sympy  # type: ignore[import-untyped]

from robustarm.codegen.model_c import ModelCode, expression_functions, friction_parameters
from robustarm.codegen.symbolic import symbols, traced
from robustarm.models.closed_form.assemble import PackedKernelMethods


def closed_form_code(model: PackedKernelMethods, *, regressor: bool) -> ModelCode:
    """B̂, Ĉ, ĝ (and Y) of a closed-form arm from its kernels, its parameters as constants."""
    kernels = model._kernels
    n = int(model.n)  # type: ignore[attr-defined]
    names = tuple(kernels.PARAMETER_NAMES)
    p = [sympy.Symbol(f"P_{name}", real=True) for name in names]
    q, dq, ddq = symbols("q", n), symbols("dq", n), symbols("ddq", n)
    B, C, g = np.empty((n, n), dtype=object), np.empty((n, n), dtype=object), np.empty(n, object)
    traced(kernels.mass_matrix_into)(p, q, B)
    traced(kernels.coriolis_into)(p, q, dq, C)
    traced(kernels.gravity_into)(p, q, g)
    Y = None
    if regressor:
        arrays = (np.array(x, dtype=object) for x in (q, dq, ddq))
        Y = np.asarray(traced(kernels.regressor)(list(p), *arrays))
    values = tuple((name, float(v)) for name, v in zip(names, model.theta, strict=True))
    return ModelCode(
        f"closed form ({type(model).__name__})",
        n,
        values + friction_parameters(model),
        expression_functions(model, B, C, g, Y),
        0 if Y is None else int(Y.shape[-1]),
    )
