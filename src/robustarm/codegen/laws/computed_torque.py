"""Computed torque (eq. 3.5–3.8, 3.11) in C: τ = B̂ (q̈_d + K_D q̃̇ + K_P q̃) + n̂.

Step for step :func:`robustarm.control.computed_torque.computed_torque_law` (with
:func:`robustarm.control.base.inverse_dynamics_torque`'s B̂ y + n̂ for a closed form).
"""

from __future__ import annotations

from robustarm.codegen.laws.common import (
    TRACKING_ERRORS,
    LawCode,
    Signal,
    constant,
    describe,
    zeroed_init,
)
from robustarm.control.computed_torque import ComputedTorque


def computed_torque_code(controller: ComputedTorque) -> LawCode:
    n = controller.model.n
    return LawCode(
        title="computed torque (inverse dynamics, §3.1)",
        equations="eq. 3.5–3.8, 3.11",
        constants=(constant("KP", controller.Kp), constant("KD", controller.Kd)),
        state=(f"double y[{n}];  /* the outer-loop input y [rad/s²] (eq. 3.8) */",),
        signals=(Signal("y", n, "y"),),
        init=zeroed_init("y"),
        step=(
            "    double e[N], de[N];",
            "    int i;",
            "    (void)t;",
            *TRACKING_ERRORS,
            "    matvec(N, N, KD, de, s->y);         /* y = q̈_d + K_D q̃̇ + K_P q̃ (eq. 3.8) */",
            "    for (i = 0; i < N; ++i) s->y[i] = ddq_d[i] + s->y[i];",
            "    matvec_add(N, N, KP, e, s->y);",
            "    model_inverse_dynamics(q, dq, s->y, tau);  /* τ = B̂ y + n̂ (eq. 3.11) */",
        ),
        helpers=("matvec", "matvec_add"),
        parameters=(("Kp", describe(controller.Kp)), ("Kd", describe(controller.Kd))),
    )
