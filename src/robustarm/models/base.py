"""The model interface and the free functions every model shares.

A model describes the joint-space dynamics of eq. 2.48 (without contact forces)::

    B(q) q̈ + C(q, q̇) q̇ + F_v q̇ + F_s sgn(q̇) + g(q) = τ

Closed-form models broadcast over leading batch axes: ``q`` of shape ``(..., n)`` gives
``B`` of shape ``(..., n, n)``. The functions here work on any object that has the methods
of :class:`Model`, so one code path serves one run and a batch of runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

from robustarm.types import Array


@runtime_checkable
class Model(Protocol):
    """What every manipulator model provides. Shapes: ``q, dq : (..., n)``."""

    @property
    def n(self) -> int:
        """Number of joints."""
        ...

    def mass_matrix(self, q: Array) -> Array:
        """B(q) : (..., n, n), symmetric positive definite (eq. 2.34)."""
        ...

    def coriolis(self, q: Array, dq: Array) -> Array:
        """C(q, q̇) : (..., n, n) in the Christoffel form of eq. 2.50–2.51."""
        ...

    def gravity(self, q: Array) -> Array:
        """g(q) : (..., n) [N·m or N] (eq. 2.45)."""
        ...

    def friction(self, dq: Array) -> Array:
        """F_v q̇ + F_s sgn(q̇) : (..., n) (eq. 2.48)."""
        ...

    def potential_energy(self, q: Array) -> Array:
        """U(q) : (...) [J], with g = ∂U/∂q (eq. 2.35–2.38)."""
        ...


def _matvec(M: Array, v: Array) -> Array:
    return np.einsum("...ij,...j->...i", M, v)


def bias_forces(model: Model, q: Array, dq: Array) -> Array:
    """n(q, q̇) = C q̇ + F q̇ + g (eq. 3.4), including Coulomb friction : (..., n)."""
    return _matvec(model.coriolis(q, dq), dq) + model.friction(dq) + model.gravity(q)


def inverse_dynamics(model: Model, q: Array, dq: Array, ddq: Array) -> Array:
    """τ = B q̈ + n(q, q̇) (eq. 2.48, 3.3) : (..., n)."""
    return _matvec(model.mass_matrix(q), ddq) + bias_forces(model, q, dq)


def forward_dynamics(model: Model, q: Array, dq: Array, tau: Array) -> Array:
    """q̈ = B⁻¹ (τ − n(q, q̇)) : (..., n)."""
    rhs = np.asarray(tau, dtype=float) - bias_forces(model, q, dq)
    return np.linalg.solve(model.mass_matrix(q), rhs[..., None])[..., 0]


def kinetic_energy(model: Model, q: Array, dq: Array) -> Array:
    """T = ½ q̇ᵀ B q̇ (eq. 2.34) : (...)."""
    return 0.5 * np.einsum("...i,...i->...", dq, _matvec(model.mass_matrix(q), dq))


def total_energy(model: Model, q: Array, dq: Array) -> Array:
    """T + U : (...) [J]."""
    return kinetic_energy(model, q, dq) + model.potential_energy(q)


# Step for the numerical derivatives of B. A fourth-order central difference with this step has
# a truncation error ~h⁴·|B⁽⁵⁾| and a round-off error ~eps·|B|/h, both near 1e-11 for arms of
# metres and tens of kilograms.
_FD_STEP = 1e-3


def mass_matrix_partials(mass_matrix: Callable[[Array], Array], q: Array) -> Array:
    """∂B/∂q_k by a fourth-order central difference : (..., k, n, n)."""
    q = np.asarray(q, dtype=float)
    n = q.shape[-1]
    h = _FD_STEP
    partials = []
    for k in range(n):
        step = np.zeros(n)
        step[k] = h
        partials.append(
            (
                -mass_matrix(q + 2 * step)
                + 8 * mass_matrix(q + step)
                - 8 * mass_matrix(q - step)
                + mass_matrix(q - 2 * step)
            )
            / (12 * h)
        )
    return np.stack(partials, axis=-3)


def christoffel_symbols(mass_matrix: Callable[[Array], Array], q: Array) -> Array:
    """The Christoffel symbols of the first kind, c_ijk (eq. 2.51) : (..., n, n, n).

    c_ijk = ½ (∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i), from B(q) alone by numerical
    differentiation (see :func:`mass_matrix_partials`).

    (The seed prints the last sign of eq. 2.51 as "+"; the minus is the one that makes
    Ḃ − 2C skew, as eq. 2.54 and the seed's own two-link symbols show.)
    """
    dB = mass_matrix_partials(mass_matrix, q)  # dB[..., k, i, j] = ∂b_ij/∂q_k
    d_ij_k = np.moveaxis(dB, -3, -1)  # [..., i, j, k] = ∂b_ij/∂q_k
    d_ik_j = np.swapaxes(dB, -3, -2)  # [..., i, j, k] = ∂b_ik/∂q_j
    d_jk_i = dB  # [..., i, j, k] = ∂b_jk/∂q_i
    return 0.5 * (d_ij_k + d_ik_j - d_jk_i)


def christoffel_coriolis(mass_matrix: Callable[[Array], Array], q: Array, dq: Array) -> Array:
    """C(q, q̇) from B(q) alone: c_ij = Σ_k c_ijk q̇_k (eq. 2.50) : (..., n, n).

    Any model that has an inertia matrix gets a C for which Ḃ − 2C is skew symmetric.
    """
    return np.einsum("...ijk,...k->...ij", christoffel_symbols(mass_matrix, q), dq)


def mass_matrix_rate(mass_matrix: Callable[[Array], Array], q: Array, dq: Array) -> Array:
    """Ḃ = Σ_k ∂B/∂q_k q̇_k : (..., n, n)."""
    return np.einsum("...kij,...k->...ij", mass_matrix_partials(mass_matrix, q), dq)
