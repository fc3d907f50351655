"""Slotine–Li (control/slotine_li.py) in C, written by hand: its anti-windup is a Python branch
on the torque, and the tape has no call of the model's regressor yet (sliding mode, which
shares its s, is taped from its Python: codegen/laws/traced.py).

s = q̃̇ + Λ q̃, q̇_r = q̇_d + Λ q̃, q̈_r = q̈_d + Λ q̃̇. Slotine–Li's π̂ is state,
integrated by explicit Euler, π̂_k = π̂_{k−1} + (t_k − t_{k−1}) Γ Yᵀ s, and held while the
torque exceeds the drives' limits (anti-windup); its split regressor Y(q, q̇, q̇_r, q̈_r) is
polarised from the model's Y(q, q̇, q̈) exactly as :func:`~robustarm.control.slotine_li.
split_regressor` does.
"""

from __future__ import annotations

import numpy as np

from robustarm.codegen.laws.common import LawCode, Signal, constant, describe
from robustarm.control.slotine_li import SlotineLi

_REFERENCE = (
    "    for (i = 0; i < N; ++i) {",
    "        const double e = q_d[i] - q[i], de = dq_d[i] - dq[i];",
    "        s->s[i] = de + LAMBDA[i] * e;        /* s = q̃̇ + Λ q̃ */",
    "        dq_r[i] = dq_d[i] + LAMBDA[i] * e;",
    "        ddq_r[i] = ddq_d[i] + LAMBDA[i] * de;",
    "    }",
)


def slotine_li_code(controller: SlotineLi, p: int) -> LawCode:
    """u = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D s, π̂̇ = Γ Yᵀ s, π̂ held while |u| exceeds the limits."""
    n = controller.model.n
    pi0 = np.asarray(controller.model.parameter_vector(), dtype=float)
    limit = controller.torque_limit
    consts = [
        constant("LAMBDA", controller.Lambda),
        constant("KD", controller.Kd),
        constant("GAMMA", controller.Gamma),
        constant("PI_INITIAL", pi0),
    ]
    windup: tuple[str, ...] = ()
    if limit:
        consts.append(constant("TORQUE_LIMIT", limit))
        windup = (
            "    for (i = 0; i < N; ++i) if (fabs(tau[i]) > TORQUE_LIMIT[i]) break;",
            "    if (i < N) {",
            "        /* anti-windup by conditional integration: hold π̂ while saturated */",
            "        for (j = 0; j < P; ++j) s->pi_hat[j] = pi_prev[j];",
            "        matvec(N, P, Y, s->pi_hat, tau);",
            "        matvec_add(N, N, KD, s->s, tau);",
            "        status = STATUS_SATURATED;",
            "    }",
        )
    step = (
        "    double dq_r[N], ddq_r[N], zero[N], x[N], Y[N * P], R[N * P], Yts[P], pi_prev[P];",
        "    double dt;",
        "    int i, j;",
        *_REFERENCE,
        "    for (i = 0; i < N; ++i) zero[i] = 0.0;",
        "    /* Y(q, q̇, v, a) = [B a] + ½[Γ(q̇ + v) − Γ(q̇) − Γ(v) + g] + [g] by polarisation */",
        "    model_regressor(q, zero, zero, Y);   /* gravity */",
        "    for (i = 0; i < N; ++i) x[i] = dq[i] + dq_r[i];",
        "    model_regressor(q, x, zero, R);",
        "    {",
        "        double G[N * P], A[N * P], D[N * P], V[N * P];",
        "        for (j = 0; j < N * P; ++j) G[j] = Y[j];",
        "        model_regressor(q, zero, ddq_r, A);",
        "        model_regressor(q, dq, zero, D);",
        "        model_regressor(q, dq_r, zero, V);",
        "        for (j = 0; j < N * P; ++j) {",
        "            const double inertia = A[j] - G[j];",
        "            const double coriolis = 0.5 * (((R[j] - D[j]) - V[j]) + G[j]);",
        "            Y[j] = (inertia + coriolis) + G[j];",
        "        }",
        "    }",
        "    dt = isfinite(s->t_prev) ? t - s->t_prev : 0.0;",
        "    for (j = 0; j < P; ++j) {",
        "        double acc = 0.0;",
        "        for (i = 0; i < N; ++i) acc += Y[i * P + j] * s->s[i];",
        "        Yts[j] = acc;",
        "        pi_prev[j] = s->pi_hat[j];",
        "        s->pi_hat[j] = pi_prev[j] + (dt * GAMMA[j]) * Yts[j];",
        "    }",
        "    matvec(N, P, Y, s->pi_hat, tau);",
        "    matvec_add(N, N, KD, s->s, tau);",
        *windup,
        "    s->t_prev = t;",
    )
    init = (
        "    int i;",
        "    (void)q0;",
        "    (void)dq0;",
        "    s->t_prev = NAN;",
        "    for (i = 0; i < P; ++i) s->pi_hat[i] = PI_INITIAL[i];",
        "    for (i = 0; i < N; ++i) s->s[i] = 0.0;",
    )
    params = [(k, describe(getattr(controller, k))) for k in ("Lambda", "Kd", "Gamma")]
    params += [("pi_hat(0)", describe(pi0)), ("torque_limit", describe(limit) if limit else "none")]
    return LawCode(
        title="Slotine–Li adaptive control",
        equations="Slotine & Li, IJRR 6(3) 1987",
        constants=(f"#define P {p}", *consts),
        state=(
            "double t_prev;  /* time of the previous sample [s] (NAN before the first) */",
            f"double pi_hat[{p}];  /* the parameter estimate π̂ */",
            f"double s[{n}];  /* s = q̃̇ + Λ q̃ [rad/s] */",
        ),
        signals=(Signal("pi_hat", p, "π̂"), Signal("s", n, "s")),
        init=init,
        step=step,
        helpers=("matvec", "matvec_add"),
        needs_regressor=True,
        parameters=tuple(params),
    )
