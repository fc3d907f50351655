"""``robustarm info``: the quantities a designer checks before running an experiment."""

from __future__ import annotations

import numpy as np

from robustarm.analysis import (
    christoffel_bound,
    configuration_samples,
    mismatch_bounds,
    robust_rho_design,
    theorem1,
    trajectory_bounds,
)
from robustarm.config import ExperimentConfig
from robustarm.config.builders import Experiment, build
from robustarm.config.builders.conditions import describe_conditions
from robustarm.control import (
    ComputedTorque,
    PDPlus,
    RobustInverseDynamics,
    error_system,
    lyapunov_matrix,
)
from robustarm.models.base import christoffel_symbols
from robustarm.models.conformance import check_model


def _matrix(M: np.ndarray) -> str:
    return np.array2string(np.asarray(M), precision=4, suppress_small=True, max_line_width=100)


def _lyapunov_section(controller: ComputedTorque | RobustInverseDynamics) -> list[str]:
    Kp, Kd = controller.Kp, controller.Kd
    P = np.asarray(controller.P) if isinstance(controller, RobustInverseDynamics) else None
    P = np.eye(2 * len(Kp)) if P is None else P
    H_tilde, _ = error_system(Kp, Kd)
    return [
        "Lyapunov matrix Q (H̃ᵀQ + QH̃ = −P, eq. 3.24):",
        _matrix(lyapunov_matrix(Kp, Kd, P)),
        "",
        "eigenvalues of H̃ = [[0, I], [−K_P, −K_D]]:",
        _matrix(np.linalg.eigvals(H_tilde)),
    ]


def _model_section(experiment: Experiment) -> list[str]:
    lines = []
    rng = np.random.default_rng(0)
    q = configuration_samples(experiment.plant.n, 73)
    for label, m in (("plant", experiment.plant.model), ("controller's model", experiment.model)):
        eig = np.linalg.eigvalsh(m.mass_matrix(q))
        report = check_model(m, rng=rng)
        failures = report.failures()
        lines += [
            "",
            f"{label}: eigenvalues of B(q) in [{eig.min():.4g}, {eig.max():.4g}] kg·m²",
            f"  ‖B − Bᵀ‖ {report.symmetry_error:.1e}, ‖Ḃ − 2C + (Ḃ − 2C)ᵀ‖ {report.skew_error:.1e},"
            f" C vs Christoffel {report.christoffel_error:.1e}, energy drift "
            f"{report.energy_drift:.1e}, forward∘inverse {report.inverse_error:.1e} (relative)",
            f"  conformance: {'passed' if not failures else 'FAILED ' + ', '.join(failures)}",
        ]
    return lines


def _bounds_section(experiment: Experiment) -> list[str]:
    config, plant, model = experiment.config, experiment.plant.model, experiment.model
    a = config.analysis
    q = configuration_samples(plant.n, a.grid_points)
    grid = (
        f"{a.grid_points} points per joint over [−π, π) ({len(q)} configurations)"
        if len(q) == a.grid_points**plant.n
        else f"{len(q)} random configurations"
    )
    sim = config.simulation
    k_qd1, k_qd2 = trajectory_bounds(experiment.trajectory, sim.t_final, sim.dt_control)
    # the plant's B(q) and Christoffel symbols serve three of the bounds: computed once
    B = plant.mass_matrix(q)
    symbols = christoffel_symbols(plant.mass_matrix, q)
    kc = christoffel_bound(plant, q, symbols=symbols)
    mm = mismatch_bounds(plant, model, q, k_qd1, B=B, plant_symbols=symbols)
    controller = experiment.controller
    K_norm = (
        float(np.linalg.norm(np.hstack([controller.Kp, controller.Kd]), 2))
        if isinstance(controller, ComputedTorque | RobustInverseDynamics)
        else 0.0
    )
    rho = robust_rho_design(
        plant, model, q, Q_M=k_qd2, velocity_range=a.velocity_range, K_norm=K_norm, B=B
    )
    lines = [
        "",
        f"bounds of §3.2–3.3 (configurations: {grid}; trajectory over 0–{sim.t_final:g} s):",
        f"  k_qd1 = sup‖q̇_d‖ = {k_qd1:.4g} rad/s, k_qd2 = Q_M = sup‖q̈_d‖ = {k_qd2:.4g} rad/s²",
        f"  K_C = {kc.K_C:.4g} (max ‖C(q, x)‖₂ over unit x, 5° directions); "
        f"n² max|c_ijk| = {kc.K_C_symbols:.4g} (eq. 3.51)",
        f"  δ_M = {mm.delta_M:.4g} kg·m², δ_C = {mm.delta_C:.4g} kg·m²/s, "
        f"δ_g = {mm.delta_g:.4g} N·m (eq. 3.47–3.49); B(q) eigenvalues in "
        f"[{mm.m1:.4g}, {mm.m2:.4g}]",
        f"  eq. 3.34: B_m = {rho.B_m:.4g}, B_M = {rho.B_M:.4g} 1/(kg·m²), α = {rho.alpha:.4g} for "
        f"this B̂ ({rho.alpha_constant:.4g} for B̂ = 2/(B_M + B_m) I), Φ = {rho.Phi:.4g} N·m over "
        f"|q̇_i| ≤ {rho.velocity_range:g} rad/s",
    ]
    if np.isnan(rho.rho0):
        lines.append("  the bound-based ρ does not exist: α ≥ 1 (eq. 3.30 fails)")
    elif K_norm > 0:
        lines.append(
            f"  designed ρ = {rho.rho0:.4g} + {rho.rho1:.4g}·‖ξ‖ rad/s² (eq. 3.34, "
            f"‖K‖ = {K_norm:.4g})"
        )
    if isinstance(controller, PDPlus):
        ref0 = experiment.trajectory(0.0)
        q0 = np.zeros(plant.n) if sim.q0 is None else np.asarray(sim.q0)
        dq0 = np.zeros(plant.n) if sim.dq0 is None else np.asarray(sim.dq0)
        friction = getattr(plant, "joint_friction", None)
        viscous = tuple(friction.viscous) if friction is not None and friction.viscous else (0.0,)
        coulomb = tuple(friction.coulomb) if friction is not None and friction.coulomb else (0.0,)
        report = theorem1(
            controller.Kp,
            controller.Kd,
            mm,
            K_C=kc.K_C,
            k_qd1=k_qd1,
            k_qd2=k_qd2,
            e_max=a.error_range,
            de_max=a.error_rate_range,
            e0=ref0.q - q0,
            de0=ref0.dq - dq0,
            B0=plant.mass_matrix(q0),
            viscous=(min(viscous), max(viscous)),
            coulomb_norm=float(np.linalg.norm(coulomb)),
        )
        lines += [
            "",
            f"Theorem 1 (PD+), gains over |q̃_i| ≤ {a.error_range:g} rad, "
            f"|q̃̇_i| ≤ {a.error_rate_range:g} rad/s:",
            f"  k_p1 = {report.k_p1:.4g}, k_p2 = {report.k_p2:.4g}, k_d1 = {report.k_d1:.4g}, "
            f"k_d2 = {report.k_d2:.4g}",
        ]
        if report.failures:
            lines += [f"  condition fails: {f}" for f in report.failures]
        else:
            lines.append(
                f"  conditions hold: k_d1 > δ_C, K_p^m and K_p^M positive definite; "
                f"α = {report.alpha:.3g}, ε = {report.epsilon:.4g}, μ = {report.mu:.3g}"
            )
            lines.append(f"  ultimate bound r = {report.radius:.4g} on ‖(q̃, q̃̇)‖ (eq. 3.96)")
    return lines


def describe_experiment(config: ExperimentConfig) -> str:
    experiment = build(config)
    controller = experiment.controller
    lines = [f"experiment {config.name}: {config.controller.type}", ""]
    conditions = describe_conditions(config)
    if conditions:
        lines += ["real-hardware conditions: " + "; ".join(conditions), ""]
    if isinstance(controller, ComputedTorque | RobustInverseDynamics):
        lines += _lyapunov_section(controller)
    lines += _model_section(experiment)
    lines += _bounds_section(experiment)
    return "\n".join(lines)
