"""A rigid-body tree's (URDF, the Panda, the UR5) dynamics as C: the compiled engine's RNEA,
CRBA and Coriolis recursions over the packed tree
(:mod:`robustarm.models.tree.recursions.rigid_body`), taped
into straight-line code (:mod:`.tape`) with the tree's placements and inertias folded in.

As the Python model (:class:`~robustarm.models.tree.model.PinocchioModel`): B̂ by the CRBA,
n̂ = Newton–Euler with q̈ = 0 plus friction (``pinocchio.nle``), the inverse dynamics by one
Newton–Euler pass plus friction (``pinocchio.rnea``), Ĉ in the Christoffel form.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.codegen.model_c import ModelCode, friction_function, friction_parameters
from robustarm.codegen.tape import Tape, run, straight_line, trace
from robustarm.models.tree.recursions import rigid_body
from robustarm.models.tree.recursions.spatial import H_ARMATURE, H_INERTIA, H_PARENT
from robustarm.models.tree.recursions.tree_pack import pack_tree
from robustarm.resources import ConfigError


def _function(signature: str, tape: Any, out: Any, target: str, reads: tuple[str, ...]) -> str:
    body = straight_line(tape, [(f"{target}[{i}]", x) for i, x in enumerate(np.ravel(out))])
    text = "\n".join(body)
    unused = [f"    (void){name};" for name in reads if f"{name}[" not in text]
    return "\n".join([signature, "{", *unused, *body, "}"])


def _with_friction(name: str, signature: str, call: str, target: str) -> str:
    return f"""{signature}
{{
    double f[N];
    int i;
    {call}
    model_friction(dq, f);
    for (i = 0; i < N; ++i) {target}[i] = {target}[i] + f[i];
}}"""


def _parameters(theta: Any, names: tuple[str, ...]) -> tuple[tuple[str, float], ...]:
    out: list[tuple[str, float]] = []
    o_par, o_in, o_arm = int(theta[H_PARENT]), int(theta[H_INERTIA]), int(theta[H_ARMATURE])
    for i, name in enumerate(names):
        m = float(theta[o_in + 10 * i])
        out += [(f"{name}.parent", float(theta[o_par + i])), (f"{name}.mass", m)]
        out += [(f"{name}.m*c[{k}]", float(theta[o_in + 10 * i + 1 + k])) for k in range(3)]
        out.append((f"{name}.armature", float(theta[o_arm + i])))
    return tuple(out)


# Pinocchio's dynamic parameters per body (m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz) as
# entries of the packed inertia (m, h, Ixx Ixy Ixz Iyy Iyz Izz).
_PACKED = (0, 1, 2, 3, 4, 5, 7, 6, 8, 9)


def _regressor(theta: Any, n: int) -> tuple[Tape, Any]:
    """Y(q, q̇, q̈) (n, 11n) as :meth:`PinocchioModel.regressor`: τ is linear in each body's
    inertial parameters, so column k is the RNEA of the tree with parameter k alone set to 1
    (gravity kept, armature 0); then one column per joint for its armature, q̈_i. One tape
    for all columns: the kinematics they share is recorded once."""
    tape = Tape()
    q, dq, ddq = (np.array(tape.inputs(a, n), dtype=object) for a in ("q", "dq", "ddq"))
    o_in, o_arm = int(theta[H_INERTIA]), int(theta[H_ARMATURE])
    Y = np.zeros((n, 11 * n), dtype=object)
    for body in range(n):
        for b, k in enumerate(_PACKED):
            unit = np.array(theta, dtype=float)
            unit[o_in : o_in + 10 * n] = 0.0
            unit[o_arm : o_arm + n] = 0.0
            unit[o_in + 10 * body + k] = 1.0
            Y[:, 10 * body + b] = run(rigid_body.rnea_into, unit, (q, dq, ddq), (n,),
                                      rigid_body.WORK_ROWS)  # fmt: skip
    for i in range(n):
        Y[i, 10 * n + i] = ddq[i]
    return tape, Y


def tree_code(model: Any, *, regressor: bool) -> ModelCode:
    """B̂, n̂, Ĉ, ĝ, the inverse dynamics (and Y) of a Pinocchio tree as straight-line C."""
    theta = pack_tree(model.tree)
    if isinstance(theta, str):
        raise ConfigError(f"model: the tree cannot be exported: {theta}")
    n = int(model.n)
    rows = rigid_body.WORK_ROWS
    q, dq, ddq = ("q", n), ("dq", n), ("ddq", n)
    tape_B, B = trace(rigid_body.crba_into, theta, [q], (n, n), rows)
    tape_g, g = trace(rigid_body.gravity_into, theta, [q], (n,), rows)
    tape_C, C = trace(rigid_body.coriolis_into, theta, [q, dq], (n, n), rows)
    tape_n, nb = trace(rigid_body.bias_into, theta, [q, dq], (n,), rows)
    tape_r, tau = trace(rigid_body.rnea_into, theta, [q, dq, ddq], (n,), rows)
    functions: tuple[tuple[str, str], ...] = (
        ("model_mass", _function("static void model_mass(const double q[], double B[])",
                                 tape_B, B, "B", ("q",))),
        ("model_coriolis", _function(
            "static void model_coriolis(const double q[], const double dq[], double C[])",
            tape_C, C, "C", ("q", "dq"))),
        ("model_gravity", _function("static void model_gravity(const double q[], double g[])",
                                    tape_g, g, "g", ("q",))),
        ("model_friction", friction_function(model, n)),
        ("model_nle", _function(
            "static void model_nle(const double q[], const double dq[], double nb[])",
            tape_n, nb, "nb", ("q", "dq"))),
        ("model_bias", _with_friction(
            "model_bias",
            "static void model_bias(const double q[], const double dq[], double nb[])",
            "model_nle(q, dq, nb);  /* Newton–Euler with q̈ = 0 (pinocchio.nle) */", "nb")),
        ("model_rnea", _function(
            "static void model_rnea(const double q[], const double dq[], const double ddq[], "
            "double tau[])", tape_r, tau, "tau", ("q", "dq", "ddq"))),
        ("model_inverse_dynamics", _with_friction(
            "model_inverse_dynamics",
            "static void model_inverse_dynamics(const double q[], const double dq[], "
            "const double ddq[], double tau[])",
            "model_rnea(q, dq, ddq, tau);  /* one Newton–Euler pass (pinocchio.rnea) */", "tau")),
    )  # fmt: skip
    size = 0
    if regressor:
        tape_Y, Y = _regressor(theta, n)
        size = int(Y.shape[1])
        signature = (
            "static void model_regressor(const double q[], const double dq[], "
            "const double ddq[], double Y[])"
        )
        functions += (
            ("model_regressor", _function(signature, tape_Y, Y, "Y", ("q", "dq", "ddq"))),
        )
    names = tuple(model.joint_names)
    return ModelCode(
        f"rigid-body tree ({type(model).__name__}, RNEA/CRBA of "
        "robustarm.models.tree.recursions.rigid_body)",
        n,
        _parameters(theta, names) + friction_parameters(model),
        functions,
        size,
    )
