"""A rigid-body tree's (URDF, the Panda, the UR5) dynamics as C: the compiled engine's RNEA,
CRBA and Coriolis recursions over the packed tree (:mod:`robustarm.fast.rigid_body`), taped
into straight-line code (:mod:`.tape`) with the tree's placements and inertias folded in.

As the Python model (:class:`~robustarm.models.tree.model.PinocchioModel`): B̂ by the CRBA,
n̂ = Newton–Euler with q̈ = 0 plus friction (``pinocchio.nle``), the inverse dynamics by one
Newton–Euler pass plus friction (``pinocchio.rnea``), Ĉ in the Christoffel form.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.config import ConfigError
from robustarm.export.model_c import ModelCode, friction_function
from robustarm.export.tape import straight_line, trace
from robustarm.fast import rigid_body
from robustarm.fast.spatial import H_ARMATURE, H_INERTIA, H_PARENT
from robustarm.fast.tree_pack import pack_tree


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


def tree_code(model: Any, *, regressor: bool) -> ModelCode:
    """B̂, n̂, Ĉ, ĝ and the inverse dynamics of a Pinocchio tree as straight-line C."""
    if regressor:
        raise ConfigError(
            "controller: Slotine–Li on a rigid-body tree cannot be exported yet: expected a "
            "closed-form arm (two_link, scara) as its model"
        )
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
    functions = (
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
    names = tuple(model.joint_names)
    return ModelCode(
        f"rigid-body tree ({type(model).__name__}, RNEA/CRBA of robustarm.fast.rigid_body)",
        n,
        _parameters(theta, names),
        functions,
    )
