"""The robust law of §3.2 (eq. 3.20–3.27, 3.34, 3.41) in C, with every ρ law of control/rho.py.

Step for step :func:`robustarm.control.robust.robust_law`: ξ = [q̃; q̃̇], V = ξᵀQξ, z = DᵀQξ,
V̇ from the difference quotient (optionally low-passed), ρ from its law, w = ρ z/‖z‖ (or
ρ z/ε inside the layer), τ = B̂ (q̈_d + K_D q̃̇ + K_P q̃ + w) + n̂.
"""

from __future__ import annotations

from robustarm.codegen.laws.common import LawCode, Signal, constant, describe
from robustarm.codegen.model_c import c_number
from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho
from robustarm.control.robust import RobustInverseDynamics
from robustarm.resources import ConfigError


def refuse_privileged(controller: RobustInverseDynamics) -> None:
    """ConfigError for V̇ from the plant's acceleration, which no robot can measure."""
    if controller.vdot_source == "plant_acceleration":
        raise ConfigError(
            "controller.vdot_source = 'plant_acceleration' is a privileged simulation signal "
            "(the plant's true q̈) that no robot has: expected 'difference' or "
            "'filtered_difference', e.g. --set controller.vdot_source=difference"
        )


def _rho_update(law: object) -> tuple[list[str], list[str], list[tuple[str, str]]]:
    """C computing ``rho`` from ``rho_prev``, ``xi_norm``, ``z_norm``, ``Vdot``, ``dt``."""
    if isinstance(law, FixedRho):
        return (
            [constant("RHO_FIXED", law.rho)],
            ["    rho = RHO_FIXED;"],
            [("ρ", c_number(law.rho))],
        )
    if isinstance(law, BoundRho):
        consts = [constant(f"RHO_{k}", getattr(law, k)) for k in ("alpha", "Q_M", "Phi", "B_M")]
        body = [
            "    /* eq. 3.34, re-evaluated every sample */",
            "    rho = (RHO_alpha * RHO_Q_M + RHO_alpha * K_NORM * xi_norm + RHO_B_M * RHO_Phi)"
            " / (1 - RHO_alpha);",
        ]
        return (
            consts,
            body,
            [(k, c_number(getattr(law, k))) for k in ("alpha", "Q_M", "Phi", "B_M")],
        )
    if isinstance(law, AdaptiveRho):
        keys = ("rate", "rho0", "dead_zone", "vdot_threshold", "leakage", "rho_max")
        consts = [constant(f"RHO_{k}", getattr(law, k)) for k in keys]
        body = [
            "    /* ρ̇ = K·[V̇ > V̇_th and ‖z‖ ≥ z_0] − σ(ρ − ρ0) by explicit Euler, projected onto",
            "       [0, ρ_max] (control.rho.adaptive_rho_step) */",
            "    {",
            "        double step = (Vdot > RHO_vdot_threshold && z_norm >= RHO_dead_zone)"
            " ? RHO_rate * dt : 0.0;",
            "        double next;",
            "        if (RHO_leakage > 0) {",
            "            double leak = RHO_leakage * dt;",
            "            step -= (leak < 1.0 ? leak : 1.0) * (rho_prev - RHO_rho0);",
            "        }",
            "        next = rho_prev + step;",
            "        next = next > 0.0 ? next : 0.0;",
            "        rho = next < RHO_rho_max ? next : RHO_rho_max;",
            "        if (rho == RHO_rho_max) status = STATUS_SATURATED;",
            "    }",
        ]
        return consts, body, [(k, c_number(getattr(law, k))) for k in keys]
    raise ConfigError(f"controller.rho: a {type(law).__name__} cannot be exported")


# V̇ of eq. 3.23 from the plant's true q̈ (``vdot_source = "plant_acceleration"``): a signal
# of the simulation only, so only the compiled loop asks for it; it defines the function.
PLANT_ACCELERATION = (
    "static void plant_acceleration(const void *plant, const double q[N], const double dq[N],",
    "    const double tau[N], double ddq[N]);  /* defined by the simulated loop */",
)
PRIVILEGED_VDOT = (
    "    {",
    "        /* V̇ at this sample under the torque the current ρ gives (control.robust.robust_law)",
    "           from the plant's true q̈: the last n entries of ξ̇ = [q̃̇; q̈_d − q̈] */",
    "        double w0[N], y0[N], tau0[N], acc[N];",
    "        unit_vector(N, z, rho_prev, z_norm, EPSILON, w0);",
    "        for (i = 0; i < N; ++i) y0[i] = y_pd[i] + w0[i];",
    "        matvec(N, N, B, y0, tau0);",
    "        for (i = 0; i < N; ++i) tau0[i] = tau0[i] + nb[i];",
    "        plant_acceleration(s->plant, q, dq, tau0, acc);",
    "        for (i = 0; i < N; ++i) acc[i] = ddq_d[i] - acc[i];",
    "        Vdot = 2 * (dot(N, xi + N, Qxi) + dot(N, acc, z));",
    "    }",
)


def robust_code(controller: RobustInverseDynamics, *, simulated: bool = False) -> LawCode:
    """The law's C; ``simulated``: for the compiled loop, which alone can give V̇ from the
    plant's acceleration (``export`` refuses that design: no robot measures it)."""
    privileged = controller.vdot_source == "plant_acceleration"
    if not simulated:
        refuse_privileged(controller)
    n = controller.model.n
    rho_consts, rho_body, rho_params = _rho_update(controller.rho_law)
    tau_f = controller.filter_time
    consts = [
        constant("KP", controller.Kp),
        constant("KD", controller.Kd),
        constant("Q", controller.Q),
        constant("K_NORM", controller.K_norm),
        constant("EPSILON", controller.epsilon),
        constant("TAU_F", tau_f),
        constant("RHO_INITIAL", controller.rho_law.initial()),
        *rho_consts,
    ]
    vdot = [
        "    Vdot = dt > 0 ? (V - s->V) / dt : 0.0;",
    ]
    if privileged:
        vdot = ["    z_norm = vnorm(N, z);", *PRIVILEGED_VDOT]
    elif tau_f > 0:
        vdot += [
            "    if (dt > 0) {",
            "        /* exact discretisation of τ_f V̇_f' + V̇_f = V̇, V̇ held over the sample */",
            "        const double a = exp(-dt / TAU_F);",
            "        Vdot = a * s->Vdot + (1 - a) * Vdot;",
            "    }",
        ]
    step = [
        "    double xi[2 * N], Qxi[2 * N], y_pd[N], y[N], B[N * N], nb[N];",
        "    double V, Vdot, dt, rho, xi_norm, z_norm;",
        "    const double rho_prev = s->rho;",
        "    const double *z;",
        "    int i;",
        "    for (i = 0; i < N; ++i) {",
        "        xi[i] = q_d[i] - q[i];          /* q̃ (eq. 3.9) */",
        "        xi[N + i] = dq_d[i] - dq[i];    /* q̃̇ */",
        "    }",
        "    matvec(2 * N, 2 * N, Q, xi, Qxi);",
        "    V = dot(2 * N, xi, Qxi);            /* V = ξᵀQξ (eq. 3.22) */",
        "    z = Qxi + N;                        /* z = DᵀQξ: the last n rows */",
        "    matvec(N, N, KD, xi + N, y_pd);     /* y = q̈_d + K_D q̃̇ + K_P q̃ (eq. 3.20) */",
        "    for (i = 0; i < N; ++i) y_pd[i] = ddq_d[i] + y_pd[i];",
        "    matvec_add(N, N, KP, xi, y_pd);",
        "    dt = isfinite(s->t_prev) ? t - s->t_prev : 0.0;",
        "    model_mass(q, B);",
        "    model_bias(q, dq, nb);",
        *vdot,
        "    xi_norm = vnorm(2 * N, xi);",
        "    z_norm = vnorm(N, z);",
        *(() if isinstance(controller.rho_law, BoundRho) else ("    (void)xi_norm;",)),
        *(("    (void)rho_prev;",) if not isinstance(controller.rho_law, AdaptiveRho) else ()),
        *rho_body,
        "    /* w = ρ z/‖z‖ (eq. 3.26), ρ z/ε inside the boundary layer (eq. 3.41), 0 at z = 0 */",
        "    unit_vector(N, z, rho, z_norm, EPSILON, s->w);",
        "    for (i = 0; i < N; ++i) y[i] = y_pd[i] + s->w[i];",
        "    matvec(N, N, B, y, tau);            /* τ = B̂ y + n̂ (eq. 3.5) */",
        "    for (i = 0; i < N; ++i) {",
        "        tau[i] = tau[i] + nb[i];",
        "        s->z[i] = z[i];",
        "    }",
        "    s->rho = rho;",
        "    s->V = V;",
        "    s->Vdot = Vdot;",
        "    s->t_prev = t;",
    ]
    init = [
        "    int i;",
        "    (void)q0;",
        "    (void)dq0;",
        "    s->t_prev = NAN;                    /* no adaptation at the first sample */",
        "    s->rho = RHO_INITIAL;",
        "    s->V = 0.0;",
        "    s->Vdot = 0.0;                      /* the V̇ filter starts from 0 */",
        "    for (i = 0; i < N; ++i) s->z[i] = s->w[i] = 0.0;",
    ]
    law = type(controller.rho_law).__name__
    parameters = [
        ("Kp", describe(controller.Kp)),
        ("Kd", describe(controller.Kd)),
        ("P", describe(controller.P)),
        ("Q (eq. 3.24)", describe(controller.Q)),
        ("epsilon", c_number(controller.epsilon)),
        ("vdot_source", controller.vdot_source),
        ("vdot_filter_time", c_number(tau_f)),
        ("rho law", law),
        *((f"rho.{k}", v) for k, v in rho_params),
    ]
    return LawCode(
        title=f"robust inverse dynamics (§3.2), ρ: {law}",
        equations="eq. 3.20–3.27, 3.34, 3.41",
        constants=tuple(consts) + (PLANT_ACCELERATION if privileged and simulated else ()),
        state=(
            "double t_prev;   /* time of the previous sample [s] (NAN before the first) */",
            "double rho;      /* ρ [rad/s²] */",
            "double V;        /* V = ξᵀQξ (eq. 3.22) */",
            "double Vdot;     /* the V̇ the ρ law saw (the filter's state) */",
            f"double z[{n}];  /* z = DᵀQξ */",
            f"double w[{n}];  /* the robust term w [rad/s²] */",
            *(
                ("const void *plant;  /* the simulated plant, for its true q̈ */",)
                if privileged and simulated
                else ()
            ),
        ),
        signals=(
            Signal("rho", 1, "ρ"),
            Signal("V", 1, "V"),
            Signal("Vdot", 1, "V̇"),
            Signal("z", n, "z"),
            Signal("w", n, "w"),
        ),
        init=tuple(init),
        step=tuple(step),
        helpers=("matvec", "matvec_add", "dot", "vnorm", "unit_vector"),
        parameters=tuple(parameters),
    )
