"""``robustarm info``: the quantities a designer checks before running an experiment."""

from __future__ import annotations

import numpy as np

from robustarm.build import build, build_models
from robustarm.config import ExperimentConfig
from robustarm.control import RobustInverseDynamics, error_system, lyapunov_matrix
from robustarm.models.base import Model
from robustarm.models.checks import check_model


def _inertia_range(model: Model, points: int = 181) -> tuple[float, float]:
    """Min and max eigenvalue of B(q) over a grid of q2 ∈ [−π, π] (B depends on q2 only for the
    two-link; for other models the grid spans every joint's first coordinate)."""
    q = np.zeros((points, model.n))
    q[:, -1] = np.linspace(-np.pi, np.pi, points)
    eig = np.linalg.eigvalsh(model.mass_matrix(q))
    return float(eig.min()), float(eig.max())


def describe_experiment(config: ExperimentConfig) -> str:
    experiment = build(config)
    controller = experiment.controller
    Kp, Kd = controller.Kp, controller.Kd  # type: ignore[attr-defined]
    np.set_printoptions(precision=4, suppress=True, linewidth=100)
    H_tilde, _ = error_system(Kp, Kd)
    P = (
        np.asarray(controller.P)
        if isinstance(controller, RobustInverseDynamics)
        else np.eye(2 * len(Kp))
    )
    lines = [f"experiment {config.name}: {config.controller.type}", ""]
    lines += ["Lyapunov matrix Q (H̃ᵀQ + QH̃ = −P, eq. 3.24):", str(lyapunov_matrix(Kp, Kd, P))]
    lines += ["", "eigenvalues of H̃ = [[0, I], [−K_P, −K_D]]:", str(np.linalg.eigvals(H_tilde))]
    plant_model, model = build_models(config)
    rng = np.random.default_rng(0)
    for label, m in (("plant", plant_model), ("controller's model", model)):
        lo, hi = _inertia_range(m)
        report = check_model(m, rng=rng)
        failures = report.failures()
        lines += [
            "",
            f"{label}: eigenvalues of B(q) in [{lo:.4g}, {hi:.4g}] kg·m² over q2 ∈ [−π, π]",
            f"  ‖B − Bᵀ‖ {report.symmetry_error:.1e}, ‖Ḃ − 2C + (Ḃ − 2C)ᵀ‖ {report.skew_error:.1e},"
            f" C vs Christoffel {report.christoffel_error:.1e}, energy drift "
            f"{report.energy_drift:.1e}, forward∘inverse {report.inverse_error:.1e} (relative)",
            f"  conformance: {'passed' if not failures else 'FAILED ' + ', '.join(failures)}",
        ]
    return "\n".join(lines)
