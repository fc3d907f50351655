"""The plant's forward dynamics q̈ = B(q)⁻¹(τ − n(q, q̇)) as C, from the same model emitters
as the controller's model (:mod:`.model_c`).

One function, whatever the family::

    static void plant_forward(const double *plant_p, const double q[N], const double dq[N],
                              const double tau[N], double ddq[N]);

and its two halves, ``plant_prepare(plant_p, q, dq, shared)`` — what q̈ needs of the state
alone, into ``shared`` (``PlantCode.shared`` doubles) — and ``plant_finish(plant_p, q, dq,
shared, tau, ddq)``, which together compute what ``plant_forward`` computes, to the bit: the loop
prepares a sample's true state once for the two q̈ it needs there (V̇'s and RK4's first stage).

``plant_p`` holds the plant's parameters that a batch varies (one row per run), so a campaign of
perturbed plants is one compiled loop fed different rows; what no run varies is folded into
the code as literals. Per family:

- closed forms (the seed's two-link arm, the SCARA): their own kernels traced through sympy
  (:mod:`.closed_form_c`) with every parameter read from ``plant_p`` (``theta`` order); then
  B q̈ = τ − (C q̇ + F + g) solved by Cramer's rule (n = 2) or a Cholesky factorisation, as the
  reference loop's ``np.linalg.solve`` does to rounding;
- rigid-body trees: the articulated-body algorithm of
  :mod:`robustarm.models.tree.recursions.rigid_body` taped (:mod:`.tape`) with the packed
  tree's varying entries as inputs ``plant_p[k]`` (the ABA is O(n) and what Pinocchio's ``aba``
  computes), on τ − F(q̇);
- Lagrangian chains: their sympy B, C, g with every number folded (no entry can vary).
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.codegen.model_c import c_number, friction_function
from robustarm.codegen.tape import Tape, split, straight_line
from robustarm.models.closed_form.assemble import PackedKernelMethods
from robustarm.models.tree.recursions import rigid_body
from robustarm.resources import ConfigError


@dataclass(frozen=True)
class PlantCode:
    """``plant_forward`` and its helpers; ``theta`` the packed parameters plant_p indexes
    (``varying`` of them are read at run time, in that order)."""

    text: str
    theta: np.ndarray
    varying: tuple[int, ...]
    shared: int = 0  # doubles plant_prepare stores (0: no halves)


SOLVE = """static void plant_solve(const double B[N * N], double x[N])
{
    /* x = B⁻¹ x for B symmetric positive definite, in place */
#if N == 2
    /* Cramer's rule, as the compiled engine always did for the two-link arm */
    const double det = B[0] * B[3] - B[1] * B[2];
    const double r0 = x[0], r1 = x[1];
    x[0] = (B[3] * r0 - B[1] * r1) / det;
    x[1] = (B[0] * r1 - B[2] * r0) / det;
#else
    /* B = L Lᵀ, then forward and back substitution */
    double L[N * N];
    int i, j, k;
    for (j = 0; j < N; ++j) {
        double s = B[j * N + j];
        for (k = 0; k < j; ++k) s -= L[j * N + k] * L[j * N + k];
        L[j * N + j] = sqrt(s);
        for (i = j + 1; i < N; ++i) {
            double r = B[i * N + j];
            for (k = 0; k < j; ++k) r -= L[i * N + k] * L[j * N + k];
            L[i * N + j] = r / L[j * N + j];
        }
    }
    for (i = 0; i < N; ++i) {
        double s = x[i];
        for (k = 0; k < i; ++k) s -= L[i * N + k] * x[k];
        x[i] = s / L[i * N + i];
    }
    for (i = N - 1; i >= 0; --i) {
        double s = x[i];
        for (k = i + 1; k < N; ++k) s -= L[k * N + i] * x[k];
        x[i] = s / L[i * N + i];
    }
#endif
}"""

FORWARD_BY_SOLVE = """static void plant_terms(const double *plant_p, const double q[N],
    const double dq[N], double B[N * N], double nb[N])
{
    /* B(q) and n = C q̇ + F + g, the sums in the order of models.base. The state is read
       into locals first: B and n may be any memory, and a q that might alias them would be
       read again after each store (no sincos for cos q and sin q then: 8 % slower, measured) */
    double C[N * N], g[N], f[N], qs[N], dqs[N];
    int i, j;
    (void)plant_p;
    for (i = 0; i < N; ++i) {
        qs[i] = q[i];
        dqs[i] = dq[i];
    }
    plant_mass(plant_p, qs, B);
    plant_coriolis(plant_p, qs, dqs, C);
    plant_gravity(plant_p, qs, g);
    plant_friction(dqs, f);
    for (i = 0; i < N; ++i) {
        double s = 0.0;
        for (j = 0; j < N; ++j) s += C[i * N + j] * dqs[j];
        nb[i] = (s + f[i]) + g[i];
    }
}

static void plant_forward(const double *plant_p, const double q[N],
    const double dq[N], const double tau[N], double ddq[N])
{
    /* q̈ = B⁻¹(τ − n) */
    double B[N * N], nb[N];
    int i;
    plant_terms(plant_p, q, dq, B, nb);
    for (i = 0; i < N; ++i) ddq[i] = tau[i] - nb[i];
    plant_solve(B, ddq);
}"""

HALVES_BY_SOLVE = """static void plant_prepare(const double *plant_p, const double q[N],
    const double dq[N], double shared[])
{
    /* B, then n */
    plant_terms(plant_p, q, dq, shared, shared + N * N);
}

static void plant_finish(const double *plant_p, const double q[N], const double dq[N],
    const double shared[], const double tau[N], double ddq[N])
{
    /* q̈ = B⁻¹(τ − n) from plant_prepare's B and n */
    int i;
    (void)plant_p;
    (void)q;
    (void)dq;
    for (i = 0; i < N; ++i) ddq[i] = tau[i] - shared[N * N + i];
    plant_solve(shared, ddq);
}"""


# The plant's functions, renamed for the plant after a payload change (``after_forward``, …).
FUNCTIONS = r"\bplant_(mass|coriolis|gravity|friction|solve|terms|forward|aba|prepare|finish)\b"

# The head of a plant function, where P may go unread (the arm's g reads no length, say).
UNUSED_P = r"(static void plant_\w+\(const double \*plant_p, [^)]*\)\n\{\n)"


def _as_plant(text: str) -> str:
    """A controller-model function (``model_*``) as the plant's (``plant_*``), reading P."""
    text = re.sub(
        r"static void model_(\w+)\(", r"static void plant_\1(const double *plant_p, ", text
    )
    text = re.sub(r"\bmodel_(\w+)\(", r"plant_\1(plant_p, ", text)
    # friction takes no parameters from P (a batch shares the plant's friction)
    text = text.replace("static void plant_friction(const double *plant_p, ", "static void "
                        "plant_friction(")  # fmt: skip
    text = text.replace("plant_friction(plant_p, ", "plant_friction(")
    return text


def _closed_form(model: PackedKernelMethods, varying: tuple[int, ...], halves: bool) -> PlantCode:
    from robustarm.codegen.closed_form_c import closed_form_code

    code = closed_form_code(model, regressor=False)
    names = tuple(model._kernels.PARAMETER_NAMES)
    theta = np.asarray(model.theta, dtype=float)
    wanted = ("model_mass", "model_coriolis", "model_gravity")
    texts = [_as_plant(t) for name, t in code.functions if name in wanted]
    position = {k: i for i, k in enumerate(varying)}
    body = "\n\n".join(texts)
    for k, name in enumerate(names):
        value = f"plant_p[{position[k]}]" if k in position else f"({c_number(theta[k])})"
        body = re.sub(rf"\bP_{re.escape(name)}\b", value, body)
    # a function that reads no P still takes it, for one signature per family
    body = re.sub(UNUSED_P, r"\1    (void)plant_p;\n", body)
    n = int(model.n)  # type: ignore[attr-defined]
    friction = friction_function(model, n).replace("model_friction", "plant_friction")
    text, shared = _by_solve([friction, body], n, halves)
    return PlantCode(text, theta, varying, shared)


def _by_solve(parts: list[str], n: int, halves: bool) -> tuple[str, int]:
    """A solving family's text after its ``parts`` (friction, B, C, g) and the doubles its
    ``plant_prepare`` stores (B and n; 0 without the halves)."""
    tail = [SOLVE, FORWARD_BY_SOLVE, *([HALVES_BY_SOLVE] if halves else [])]
    return "\n\n".join([*parts, *tail]), (n * n + n if halves else 0)


def _tree(model: Any, varying: tuple[int, ...], halves: bool) -> PlantCode:
    from robustarm.models.tree.recursions.tree_pack import pack_tree

    theta = pack_tree(model.tree)
    if isinstance(theta, str):
        raise ConfigError(f"plant: the tree cannot be compiled: {theta}")
    n = int(model.n)
    tape = Tape()
    symbolic = np.array(theta, dtype=object)
    for k, value in zip(varying, tape.inputs("plant_p", len(varying)), strict=True):
        symbolic[k] = value
    q, dq, f = (np.array(tape.inputs(a, n), dtype=object) for a in ("q", "dq", "f"))
    work = np.zeros((rigid_body.WORK_ROWS, n), dtype=object)
    out = np.zeros(n, dtype=object)
    try:
        rigid_body.aba_into(symbolic, q, dq, f, out, work)
    except TypeError as error:  # the recursion branched on a varying entry (its structure)
        raise ConfigError(
            f"plant: a batch varies the tree's structure, not only numbers: {error}"
        ) from None
    outputs = [(f"ddq[{i}]", x) for i, x in enumerate(out)]
    body = straight_line(tape, outputs)
    reads = "\n".join(body)
    unused = [f"    (void){a};" for a in ("plant_p", "q", "dq") if f"{a}[" not in reads]
    friction = friction_function(model, n).replace("model_friction", "plant_friction")
    forward = "\n".join([
        "static void plant_aba(const double *plant_p, const double q[N], const double dq[N],",
        "    const double f[N], double ddq[N])",
        "{",
        "    /* the articulated-body algorithm (rigid_body.aba_into), taped */",
        *unused,
        *body,
        "}",
        "",
        "static void plant_forward(const double *plant_p, const double q[N], const double dq[N],",
        "    const double tau[N], double ddq[N])",
        "{",
        "    double f[N];",
        "    int i;",
        "    plant_friction(dq, f);",
        "    for (i = 0; i < N; ++i) f[i] = tau[i] - f[i];  /* τ − F(q̇), as PinocchioModel */",
        "    plant_aba(plant_p, q, dq, f, ddq);",
        "}",
    ])  # fmt: skip
    parts, shared = [friction, forward], 0
    # the halves double the tree's C (its compile: +0.4-1 s for the Panda): where asked only
    split = _halves(tape, outputs) if halves else None
    if split is not None:
        parts, shared = [*parts, split[0]], split[1]
    return PlantCode("\n\n".join(parts), np.asarray(theta, dtype=float), varying, shared)


def _halves(tape: Tape, outputs: list[tuple[str, Any]]) -> tuple[str, int] | None:
    """The taped ABA as ``plant_prepare`` (what does not read τ − F(q̇): the kinematics, the
    articulated inertias — most of its work) and ``plant_finish``; None where it cannot split."""
    halves = split(tape, outputs, "f")
    if halves is None:
        return None
    first, second, size = halves

    def unused(lines: list[str], names: tuple[str, ...]) -> list[str]:
        text = "\n".join(lines)
        return [f"    (void){a};" for a in names if not re.search(rf"\b{a}\[", text)]

    text = "\n".join([
        "static void plant_prepare(const double *plant_p, const double q[N], const double dq[N],",
        "    double shared[])",
        "{",
        "    /* the ABA's part that τ does not reach (tape.split) */",
        *unused(first, ("plant_p", "q", "dq", "shared")),
        *first,
        "}",
        "",
        "static void plant_finish(const double *plant_p, const double q[N], const double dq[N],",
        "    const double shared[], const double tau[N], double ddq[N])",
        "{",
        "    /* the rest, from plant_prepare's values: q̈ as plant_forward gives it, to the bit */",
        "    double f[N];",
        "    int i;",
        *unused(second, ("plant_p", "q", "dq", "shared")),
        "    plant_friction(dq, f);",
        "    for (i = 0; i < N; ++i) f[i] = tau[i] - f[i];  /* τ − F(q̇), as PinocchioModel */",
        *second,
        "}",
    ])  # fmt: skip
    return text, size


def _chain(model: Any, varying: tuple[int, ...], halves: bool) -> PlantCode:
    from robustarm.codegen.lagrange_c import lagrange_code

    if varying:
        raise ConfigError("plant: a Lagrangian chain's parameters cannot vary within a batch")
    code = lagrange_code(model, regressor=False)
    wanted = ("model_mass", "model_coriolis", "model_gravity")
    texts = [_as_plant(t) for name, t in code.functions if name in wanted]
    body = re.sub(UNUSED_P, r"\1    (void)plant_p;\n", "\n\n".join(texts))
    friction = friction_function(model, model.n).replace("model_friction", "plant_friction")
    text, shared = _by_solve([friction, body], model.n, halves)
    return PlantCode(text, np.zeros(0), (), shared)


def plant_code(
    model: Any, varying: tuple[int, ...] = (), *, prefix: str = "plant", halves: bool = False
) -> PlantCode:
    """``plant_forward`` of ``model``; ``varying``: the entries of its packed parameters a
    batch varies (read from plant_p at run time); ``halves``: ``plant_prepare`` and
    ``plant_finish`` too (for a loop whose law reads the plant's q̈; a tree's double its C).
    ConfigError where a family has no C form.
    ``prefix``: the functions' prefix (``after``: the plant after a payload change, whose
    functions then sit beside the first plant's)."""
    from robustarm.models.lagrange import LagrangianChain

    if isinstance(model, PackedKernelMethods):
        code = _closed_form(model, varying, halves)
    elif isinstance(model, LagrangianChain):
        code = _chain(model, varying, halves)
    else:
        trees = sys.modules.get("robustarm.models.tree.model")
        if trees is None or not isinstance(model, trees.PinocchioModel):
            raise ConfigError(f"plant: a {type(model).__name__} has no C form")
        code = _tree(model, varying, halves)
    if prefix == "plant":
        return code
    text = re.sub(FUNCTIONS, rf"{prefix}_\1", code.text)
    return PlantCode(text, code.theta, code.varying, code.shared)


__all__ = ["PlantCode", "plant_code"]
