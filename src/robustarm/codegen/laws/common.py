"""What a law's emitter hands the file writer, and the C helpers the laws share.

A law's C is the body of ``*_step`` (and of ``*_init``) over the model functions of
:mod:`robustarm.codegen.model_c` and the helpers below, whose loops add in the order of the
kernels' primitives (:mod:`robustarm.kernels`), so the C sums what the Python sums.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.codegen.model_c import c_array, c_number

HELPERS = {
    "matvec": """/* out = M v, M rows×cols row-major (kernels.matvec_into) */
static void matvec(int rows, int cols, const double *M, const double *v, double *out)
{
    int i, j;
    for (i = 0; i < rows; ++i) {
        double s = 0.0;
        for (j = 0; j < cols; ++j) s += M[i * cols + j] * v[j];
        out[i] = s;
    }
}""",
    "matvec_add": """/* out = out + M v (kernels.matvec_add_into) */
static void matvec_add(int rows, int cols, const double *M, const double *v, double *out)
{
    int i, j;
    for (i = 0; i < rows; ++i) {
        double s = 0.0;
        for (j = 0; j < cols; ++j) s += M[i * cols + j] * v[j];
        out[i] = out[i] + s;
    }
}""",
    "dot": """/* aᵀ b (kernels.dot) */
static double dot(int n, const double *a, const double *b)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}""",
    "vnorm": """/* ‖a‖₂ (kernels.norm) */
static double vnorm(int n, const double *a)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) s += a[i] * a[i];
    return sqrt(s);
}""",
    "unit_vector": """/* w = ρ z/‖z‖ (eq. 3.26), ρ z/ε inside the boundary layer (eq. 3.41),
   0 at z = 0 (control.robust.unit_vector_into) */
static void unit_vector(int n, const double *z, double rho, double z_norm, double epsilon,
    double *w)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (z_norm >= epsilon && z_norm > 0) w[i] = (rho / z_norm) * z[i];
        else if (epsilon > 0) w[i] = (rho / epsilon) * z[i];
        else w[i] = 0.0;
    }
}""",
}


@dataclass(frozen=True)
class Signal:
    """A state field logged under the Python state's field name: ``size`` doubles."""

    name: str
    size: int
    doc: str


@dataclass(frozen=True)
class LawCode:
    """One law in C: its constants, state fields, signals, and the bodies of init and step.

    The step body reads ``s`` (the state), ``t``, ``q``, ``dq``, ``q_d``, ``dq_d``, ``ddq_d``,
    writes ``tau`` and sets ``status`` (0 on entry); the init body reads ``q0``, ``dq0``.
    """

    title: str
    equations: str
    constants: tuple[str, ...]
    state: tuple[str, ...]  # C declarations inside the struct, e.g. "double rho;"
    signals: tuple[Signal, ...]
    init: tuple[str, ...]
    step: tuple[str, ...]
    helpers: tuple[str, ...] = ()
    needs_regressor: bool = False
    parameters: tuple[tuple[str, str], ...] = field(default=())  # (name, value) for the header


# The step's tracking errors q̃ = q_d − q, q̃̇ = q̇_d − q̇ into locals e[N], de[N].
TRACKING_ERRORS = (
    "    for (i = 0; i < N; ++i) {",
    "        e[i] = q_d[i] - q[i];",
    "        de[i] = dq_d[i] - dq[i];",
    "    }",
)


def zeroed_init(field: str) -> tuple[str, ...]:
    """An ``*_init`` body that starts the state vector ``field`` at zero (q0, q̇0 unused)."""
    return (
        "    int i;",
        "    (void)q0;",
        "    (void)dq0;",
        f"    for (i = 0; i < N; ++i) s->{field}[i] = 0.0;",
    )


def constant(name: str, value: object) -> str:
    """``static const double NAME[...] = {...};`` of a scalar, vector or matrix (row-major)."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return f"static const double {name} = {c_number(float(array))};"
    return f"static const double {name}[{array.size}] = {c_array(array)};"


def describe(value: object) -> str:
    """A constant as the header prints it: nested lists of exact literals."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return c_number(float(array))
    return str(array.tolist())
