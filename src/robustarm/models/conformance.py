"""Conformance checks every model must pass: the properties the seed states in §2.1.

B symmetric positive definite; Ḃ − 2C skew symmetric (eq. 2.53–2.55); C equal to the
Christoffel construction from B (eq. 2.51); energy conserved with τ = 0 and no friction;
forward ∘ inverse dynamics = identity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.integrators import rk4_step
from robustarm.models.base import (
    Array,
    Model,
    christoffel_coriolis,
    forward_dynamics,
    inverse_dynamics,
    mass_matrix_rate,
    total_energy,
)


@dataclass(frozen=True)
class _Frictionless:
    """A view of a model with its friction removed (for the energy check)."""

    model: Model

    @property
    def n(self) -> int:
        return self.model.n

    def mass_matrix(self, q: Array) -> Array:
        return self.model.mass_matrix(q)

    def coriolis(self, q: Array, dq: Array) -> Array:
        return self.model.coriolis(q, dq)

    def gravity(self, q: Array) -> Array:
        return self.model.gravity(q)

    def friction(self, dq: Array) -> Array:
        return np.zeros_like(np.asarray(dq, dtype=float))

    def potential_energy(self, q: Array) -> Array:
        return self.model.potential_energy(q)


@dataclass(frozen=True)
class ConformanceReport:
    """The worst value of each check over the sampled states (all should be near zero, except
    ``min_eigenvalue`` which must be positive)."""

    symmetry_error: float
    min_eigenvalue: float
    skew_error: float
    christoffel_error: float
    energy_drift: float
    inverse_error: float

    def failures(self, *, tol: float = 1e-8, energy_tol: float = 1e-6) -> list[str]:
        """The names of the checks that fail (relative tolerances)."""
        failed = [
            name
            for name in ("symmetry_error", "skew_error", "christoffel_error", "inverse_error")
            if getattr(self, name) > tol
        ]
        if self.energy_drift > energy_tol:
            failed.append("energy_drift")
        if not self.min_eigenvalue > 0:
            failed.append("min_eigenvalue")
        return failed


def check_model(
    model: Model,
    *,
    rng: np.random.Generator,
    samples: int = 32,
    velocity_scale: float = 2.0,
    energy_duration: float = 1.0,
    energy_step: float = 1e-3,
) -> ConformanceReport:
    """Run the conformance checks on random states ``q ~ U(−π, π)``, ``q̇ ~ N(0, scale²)``.

    Errors are relative to the size of the quantity compared (‖B‖, ‖C‖, ‖τ‖, the energy scale).
    """
    n = model.n
    q = rng.uniform(-np.pi, np.pi, size=(samples, n))
    dq = velocity_scale * rng.standard_normal((samples, n))
    ddq = rng.standard_normal((samples, n))
    B = model.mass_matrix(q)
    scale_B = float(np.abs(B).max())
    symmetry = float(np.abs(B - np.swapaxes(B, -1, -2)).max()) / scale_B
    min_eig = float(np.linalg.eigvalsh(0.5 * (B + np.swapaxes(B, -1, -2))).min())
    C = model.coriolis(q, dq)
    scale_C = max(float(np.abs(C).max()), 1e-12)
    N = mass_matrix_rate(model.mass_matrix, q, dq) - 2 * C
    skew = float(np.abs(N + np.swapaxes(N, -1, -2)).max()) / scale_C
    christoffel = float(np.abs(christoffel_coriolis(model.mass_matrix, q, dq) - C).max()) / scale_C
    tau = inverse_dynamics(model, q, dq, ddq)
    inverse = float(np.abs(forward_dynamics(model, q, dq, tau) - ddq).max())
    # Energy: free motion (τ = 0, no friction) from a few of the sampled states.
    free = _Frictionless(model)
    x = np.concatenate([q[:4], dq[:4]], axis=-1)
    e0 = total_energy(free, x[:, :n], x[:, n:])

    def f(x_: Array) -> Array:
        return np.concatenate(
            [x_[:, n:], forward_dynamics(free, x_[:, :n], x_[:, n:], np.zeros((x_.shape[0], n)))],
            axis=-1,
        )

    for _ in range(round(energy_duration / energy_step)):
        x = rk4_step(f, x, energy_step)
    e1 = total_energy(free, x[:, :n], x[:, n:])
    energy_scale = float(np.abs(e0).max()) + float(np.abs(model.potential_energy(q)).max())
    drift = float(np.abs(e1 - e0).max()) / energy_scale
    return ConformanceReport(symmetry, min_eig, skew, christoffel, drift, inverse)
