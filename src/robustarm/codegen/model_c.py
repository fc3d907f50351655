"""The controller's model B̂, Ĉ, ĝ, friction (and Y for Slotine–Li) as C functions.

Every family gives the same static functions over flat row-major arrays, so a law's C does not
depend on the family::

    model_mass(q, B)            B̂(q) (n×n)                      eq. 2.34
    model_coriolis(q, dq, C)    Ĉ(q, q̇) (n×n), Christoffel form  eq. 2.50–2.51
    model_gravity(q, g)         ĝ(q) (n)                          eq. 2.45
    model_friction(dq, f)       F̂_v q̇ + F̂_s sgn(q̇) (n)           eq. 2.48
    model_bias(q, dq, nb)       n̂ = Ĉ q̇ + F̂ + ĝ (n)              eq. 3.4
    model_regressor(q, dq, ddq, Y)  Y(q, q̇, q̈) (n×p), only where the law needs it  eq. 2.68

Closed forms are their own kernels traced through sympy (:mod:`.closed_form_c`), Lagrangian
chains their Lagrange formulation derived in sympy (:mod:`.lagrange_c`); both are printed with
common subexpressions shared (:func:`~robustarm.codegen.symbolic.c_assignments`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.codegen.escape import is_identifier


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
        wanted, kept = law, list[str]()
        for name, text in reversed(self.functions):
            if re.search(rf"\b{name}\(", wanted):
                kept.insert(0, text)
                wanted += text
        body = "\n\n".join(kept)
        constants = [
            f"static const double P_{name} = {c_number(v)};"
            for name, v in self.parameters
            # only names that are identifiers can be read by the code (a tree's "link.mass" is
            # a header line, never a constant)
            if is_identifier(name) and re.search(rf"\bP_{re.escape(name)}\b", body)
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


def friction_parameters(model: Any) -> tuple[tuple[str, float], ...]:
    """The model's friction coefficients, for the header: F_v [N·m·s/rad], F_s [N·m]."""
    friction = model.joint_friction
    return tuple(
        (f"friction.{kind}[{i}]", float(v))
        for kind in ("viscous", "coulomb")
        for i, v in enumerate(getattr(friction, kind))
    )


def friction_function(model: Any, n: int) -> str:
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


INVERSE_DYNAMICS = """static void model_inverse_dynamics(const double q[], const double dq[],
    const double ddq[], double tau[])
{
    /* τ = B̂(q) q̈ + n̂(q, q̇) (control.base.inverse_dynamics_torque) */
    double B[N * N], nb[N];
    int i, j;
    model_mass(q, B);
    model_bias(q, dq, nb);
    for (i = 0; i < N; ++i) {
        double s = 0.0;
        for (j = 0; j < N; ++j) s += B[i * N + j] * ddq[j];
        tau[i] = s + nb[i];
    }
}"""


def _function(signature: str, target: str, values: Any, inputs: tuple[tuple[str, int], ...]) -> str:
    """A static C function assigning ``target[i]`` from the flattened sympy ``values``."""
    from robustarm.codegen.symbolic import c_assignments  # sympy: only where C is printed

    body = c_assignments([(f"{target}[{i}]", e) for i, e in enumerate(np.ravel(values))], inputs)
    text = "\n".join(body)
    unused = [f"    (void){name};" for name, _ in inputs if f"{name}[" not in text]
    return "\n".join([signature, "{", *unused, *body, "}"])


def expression_functions(
    model: Any, B: Any, C: Any, g: Any, Y: Any = None
) -> tuple[tuple[str, str], ...]:
    """The model's C functions from sympy expressions in ``q_i``, ``dq_i`` (and ``ddq_i``):
    B, C (n, n), g (n,), Y (n, p) or None; friction from the model's ``joint_friction``."""
    n = int(model.n)
    q, dq = ("q", n), ("dq", n)
    functions = [
        ("model_mass", _function("static void model_mass(const double q[], double B[])", "B",
                                 B, (q,))),
        ("model_coriolis", _function(
            "static void model_coriolis(const double q[], const double dq[], double C[])", "C",
            C, (q, dq))),
        ("model_gravity", _function("static void model_gravity(const double q[], double g[])",
                                    "g", g, (q,))),
        ("model_friction", friction_function(model, n)),
        ("model_bias", BIAS),
        ("model_inverse_dynamics", INVERSE_DYNAMICS),
    ]  # fmt: skip
    if Y is not None:
        signature = (
            "static void model_regressor(const double q[], const double dq[], "
            "const double ddq[], double Y[])"
        )
        functions.append(("model_regressor", _function(signature, "Y", Y, (q, dq, ("ddq", n)))))
    return tuple(functions)
