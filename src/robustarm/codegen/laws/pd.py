"""PD+ with its gain objects in C (eq. 3.45–3.53, 3.98–3.99; control/pd_plus.py, gains.py),
written by hand: the gains are objects whose kernels fill float arrays, which the tape does not
take. PD and PID with gravity are taped from their Python (codegen/laws/traced.py)."""

from __future__ import annotations

import numpy as np

from robustarm.codegen.laws.common import (
    TRACKING_ERRORS,
    LawCode,
    Signal,
    constant,
    describe,
)
from robustarm.control.gains import ConstantGain, NonlinearDerivativeGain, NonlinearProportionalGain
from robustarm.control.pd_plus import PDPlus
from robustarm.resources import ConfigError


def _gain(name: str, gain: object) -> tuple[list[str], list[str], list[tuple[str, str]]]:
    """Constants and the C filling the n×n matrix ``name`` from e, de (control/gains.py)."""
    if isinstance(gain, ConstantGain):
        return (
            [constant(f"{name}_K", gain.K)],
            [f"    for (i = 0; i < N * N; ++i) {name}[i] = {name}_K[i];"],
            [(name, describe(gain.K))],
        )
    if isinstance(gain, NonlinearProportionalGain):
        entry = f"{name}_k[i] / ({name}_c[i] + fabs(e[i]))"  # eq. 3.98
        fields: tuple[tuple[str, tuple[float, ...]], ...] = (("k", gain.k), ("c", gain.c))
    elif isinstance(gain, NonlinearDerivativeGain):
        entry = f"{name}_h[i] / (({name}_r[i] + fabs(e[i])) * (1 + {name}_s[i] * fabs(de[i])))"
        fields = (("h", gain.h), ("r", gain.r), ("s", gain.s))  # eq. 3.99
    else:
        raise ConfigError(f"controller.{name}: a {type(gain).__name__} gain cannot be exported")
    off = np.asarray(gain.off_diagonal, dtype=float)
    consts = [constant(f"{name}_{k}", v) for k, v in fields] + [constant(f"{name}_OFF", off)]
    body = [
        "    for (i = 0; i < N; ++i)",
        "        for (j = 0; j < N; ++j)",
        f"            {name}[i * N + j] = (i == j ? {entry} : 0.0) + {name}_OFF[i * N + j];",
    ]
    params = [(f"{name}.{k}", describe(v)) for k, v in fields] + [(f"{name}.off", describe(off))]
    return consts, body, params


def pd_plus_code(controller: PDPlus) -> LawCode:
    """u = B_n q̈_d + C_n q̇_d + g_n + K_p(q̃) q̃ + K_d(q̃, q̃̇) q̃̇ (eq. 3.46, 3.53)."""
    n = controller.model.n
    kp_c, kp_body, kp_params = _gain("Kp", controller.Kp)
    kd_c, kd_body, kd_params = _gain("Kd", controller.Kd)
    return LawCode(
        title="PD+ (§3.3)",
        equations="eq. 3.45–3.53, 3.98–3.99",
        constants=tuple(kp_c + kd_c),
        state=(
            f"double Kp[{n * n}];  /* K_p(q̃) used at this sample */",
            f"double Kd[{n * n}];  /* K_d(q̃, q̃̇) */",
        ),
        signals=(Signal("Kp", n * n, "K_p"), Signal("Kd", n * n, "K_d")),
        init=(
            "    double e[N], de[N];",
            "    int i, j = 0;",
            "    (void)j;",
            "    (void)e;",
            "    (void)de;",
            "    (void)q0;",
            "    (void)dq0;",
            "    for (i = 0; i < N; ++i) e[i] = de[i] = 0.0;",
            "    { double *Kp = s->Kp, *Kd = s->Kd;",
            *kp_body,
            *kd_body,
            "    }",
        ),
        step=(
            "    double e[N], de[N], B[N * N], C[N * N], g[N];",
            "    double *Kp = s->Kp, *Kd = s->Kd;",
            "    int i, j = 0;",
            "    (void)j;",
            "    (void)i;",
            "    (void)t;",
            *TRACKING_ERRORS,
            "    model_mass(q, B);",
            "    model_coriolis(q, dq, C);",
            "    model_gravity(q, g);",
            "    matvec(N, N, B, ddq_d, tau);",
            "    matvec_add(N, N, C, dq_d, tau);",
            "    for (i = 0; i < N; ++i) tau[i] = tau[i] + g[i];",
            *kp_body,
            *kd_body,
            "    matvec_add(N, N, Kp, e, tau);",
            "    matvec_add(N, N, Kd, de, tau);",
        ),
        helpers=("matvec", "matvec_add"),
        parameters=tuple(kp_params + kd_params),
    )
