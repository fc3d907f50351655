"""The controller's model B̂, Ĉ, ĝ, friction (and Y for Slotine–Li) as C functions.

Every family gives the same static functions over flat row-major arrays, so a law's C does not
depend on the family::

    model_mass(q, B)            B̂(q) (n×n)                      eq. 2.34
    model_coriolis(q, dq, C)    Ĉ(q, q̇) (n×n), Christoffel form  eq. 2.50–2.51
    model_gravity(q, g)         ĝ(q) (n)                          eq. 2.45
    model_friction(dq, f)       F̂_v q̇ + F̂_s sgn(q̇) (n)           eq. 2.48
    model_bias(q, dq, nb)       n̂ = Ĉ q̇ + F̂ + ĝ (n)              eq. 3.4
    model_regressor(q, dq, ddq, Y)  Y(q, q̇, q̈) (n×p), only where the law needs it  eq. 2.68

Closed forms are their own kernels traced through sympy (:mod:`.symbolic`) and printed with
common subexpressions shared.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.config import ConfigError
from robustarm.export.symbolic import c_assignments, symbols, traced
from robustarm.models.closed_form.assemble import PackedKernelMethods


@dataclass(frozen=True)
class ModelCode:
    """The C text of a model's functions, and what the header says about it."""

    family: str
    n: int
    parameters: tuple[tuple[str, float], ...]  # the baked-in constants, name and value [SI]
    functions: tuple[tuple[str, str], ...]  # (name, C text), callees before callers
    regressor_size: int = 0  # p, where model_regressor is emitted

    def source(self, law: str) -> str:
        """The functions ``law`` calls (and theirs), and the parameters they read: an unused
        static function or constant is a warning under -Wall -Wextra."""
        wanted, kept = law, []
        for name, text in reversed(self.functions):
            if re.search(rf"\b{name}\(", wanted):
                kept.insert(0, text)
                wanted += text
        body = "\n\n".join(kept)
        constants = [
            f"static const double P_{name} = {c_number(v)};"
            for name, v in self.parameters
            if re.search(rf"\bP_{name}\b", body)
        ]
        return "\n".join(constants) + "\n\n" + body


def c_number(x: float) -> str:
    """A double literal that reads back as exactly ``x`` (Python's repr is the shortest one)."""
    x = float(x)
    if np.isnan(x):
        return "NAN"
    if np.isinf(x):
        return "INFINITY" if x > 0 else "(-INFINITY)"
    text = repr(x)
    return text if any(c in text for c in ".eE") else text + ".0"


def c_array(values: Any) -> str:
    """``{a, b, …}`` of a flattened array's literals."""
    return "{" + ", ".join(c_number(v) for v in np.asarray(values, dtype=float).ravel()) + "}"


def _friction(model: Any, n: int) -> str:
    friction = model.joint_friction
    lines = ["static void model_friction(const double dq[], double f[])", "{"]
    lines.append("    int i;")
    lines.append("    for (i = 0; i < N; ++i) f[i] = 0.0;")
    if friction.viscous:
        lines.append(f"    static const double Fv[N] = {c_array(friction.viscous)};")
        lines.append("    for (i = 0; i < N; ++i) f[i] = f[i] + Fv[i] * dq[i];")
    if friction.coulomb:
        lines.append(f"    static const double Fs[N] = {c_array(friction.coulomb)};")
        lines.append(
            "    for (i = 0; i < N; ++i) "
            "f[i] = f[i] + Fs[i] * (double)((dq[i] > 0.0) - (dq[i] < 0.0));"
        )
    if not (friction.viscous or friction.coulomb):
        lines.append("    (void)dq;")
    lines.append("}")
    return "\n".join(lines)


BIAS = """static void model_bias(const double q[], const double dq[], double nb[])
{
    /* n̂ = Ĉ q̇ + F̂(q̇) + ĝ (eq. 3.4), summed in the order of models.base.bias_forces */
    double C[N * N], f[N], g[N];
    int i, j;
    model_coriolis(q, dq, C);
    model_friction(dq, f);
    model_gravity(q, g);
    for (i = 0; i < N; ++i) {
        double s = 0.0;
        for (j = 0; j < N; ++j) s += C[i * N + j] * dq[j];
        nb[i] = (s + f[i]) + g[i];
    }
}"""


def _function(signature: str, body: list[str], reads: tuple[str, ...]) -> str:
    unused = [f"    (void){name};" for name in reads]
    return "\n".join([signature, "{", *unused, *body, "}"])


def closed_form_code(model: PackedKernelMethods, *, regressor: bool) -> ModelCode:
    """B̂, Ĉ, ĝ (and Y) of a closed-form arm from its kernels, its parameters as constants."""
    kernels = model._kernels
    n = int(model.n)  # type: ignore[attr-defined]
    names = tuple(kernels.PARAMETER_NAMES)
    p = [sympy_symbol(f"P_{name}") for name in names]
    q, dq, ddq = symbols("q", n), symbols("dq", n), symbols("ddq", n)
    B = np.empty((n, n), dtype=object)
    traced(kernels.mass_matrix_into)(p, q, B)
    C = np.empty((n, n), dtype=object)
    traced(kernels.coriolis_into)(p, q, dq, C)
    g = np.empty(n, dtype=object)
    traced(kernels.gravity_into)(p, q, g)
    parts = []
    for signature, target, values, inputs in (
        ("static void model_mass(const double q[], double B[])", "B", B, (("q", n),)),
        (
            "static void model_coriolis(const double q[], const double dq[], double C[])",
            "C",
            C,
            (("q", n), ("dq", n)),
        ),
        ("static void model_gravity(const double q[], double g[])", "g", g, (("q", n),)),
    ):
        flat = list(values.ravel())
        body = c_assignments([(f"{target}[{i}]", e) for i, e in enumerate(flat)], inputs)
        read = {line.split(" = ")[0].split()[-1] for line in body}
        reads = tuple(name for name, _ in inputs if not any(r.startswith(name + "_") for r in read))
        parts.append(_function(signature, body, reads))
    parts.append(_friction(model, n))
    parts.append(BIAS)
    size = 0
    if regressor:
        Y = np.asarray(traced(kernels.regressor)(list(p), np.array(q, dtype=object),
                                                  np.array(dq, dtype=object),
                                                  np.array(ddq, dtype=object)))  # fmt: skip
        size = int(Y.shape[-1])
        inputs = (("q", n), ("dq", n), ("ddq", n))
        body = c_assignments([(f"Y[{i}]", e) for i, e in enumerate(Y.ravel())], inputs)
        signature = (
            "static void model_regressor(const double q[], const double dq[], "
            "const double ddq[], double Y[])"
        )
        read = {line.split(" = ")[0].split()[-1] for line in body}
        reads = tuple(name for name, _ in inputs if not any(r.startswith(name + "_") for r in read))
        parts.append(_function(signature, body, reads))
    functions = tuple((re.search(r"(model_\w+)\(", text).group(1), text) for text in parts)  # type: ignore[union-attr]
    values = tuple((name, float(v)) for name, v in zip(names, model.theta, strict=True))
    family = f"closed form ({type(model).__name__})"
    return ModelCode(family, n, values, functions, size)


def sympy_symbol(name: str) -> Any:
    import sympy

    return sympy.Symbol(name, real=True)


def model_code(model: Any, *, regressor: bool = False) -> ModelCode:
    """The C of the controller's model, or ConfigError naming the families export knows."""
    if isinstance(model, PackedKernelMethods):
        return closed_form_code(model, regressor=regressor)
    raise ConfigError(
        f"model: a {type(model).__name__} cannot be exported yet: expected a closed-form arm "
        "(two_link, scara)"
    )
