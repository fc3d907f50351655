"""Kinetic-energy terms Jᵀ M J, their exact q-partials, and the Christoffel construction of C.

A rigid body with spatial velocity V = [ṗ; ω] = J q̇ and 6 × 6 inertia M has kinetic energy
½ q̇ᵀ Jᵀ M J q̇, so each body adds Jᵀ M J to B (eq. 2.24, 2.32, 2.34). With analytic ∂J/∂q_k
and ∂M/∂q_k the partials ∂B/∂q_k are exact, and so are the Christoffel symbols (eq. 2.51).
"""

from __future__ import annotations

import numpy as np

from robustarm.types import Array


def quadratic_terms(J: Array, M: Array) -> Array:
    """Jᵀ M J : (..., p, n, n) for stacks J : (..., p, 6, n) and M : (..., p, 6, 6)."""
    return np.einsum("...pai,...pab,...pbj->...pij", J, M, J)


def quadratic_partials(J: Array, dJ: Array, M: Array, dM: Array) -> Array:
    """∂(Jᵀ M J)/∂q_k : (..., p, k, n, n).

    J : (..., p, 6, n), dJ : (..., p, k, 6, n), M : (..., p, 6, 6) symmetric,
    dM : (..., p, k, 6, 6). ∂(Jᵀ M J) = X + Xᵀ + Jᵀ ∂M J with X = Jᵀ M ∂J (M symmetric).
    """
    MJ = M @ J
    X = np.einsum("...pai,...pkaj->...pkij", MJ, dJ)
    JdMJ = np.swapaxes(J, -1, -2)[..., None, :, :] @ dM @ J[..., None, :, :]
    return X + np.swapaxes(X, -1, -2) + JdMJ


def christoffel_from_partials(dB: Array) -> Array:
    """c_ijk = ½ (∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) (eq. 2.51) : (..., i, j, k).

    dB : (..., k, i, j) with dB[..., k, i, j] = ∂b_ij/∂q_k. (The seed prints the last sign of
    eq. 2.51 as "+"; the minus is the one that makes Ḃ − 2C skew, eq. 2.54.)
    """
    return 0.5 * (np.moveaxis(dB, -3, -1) + np.swapaxes(dB, -3, -2) - dB)


def coriolis_product(dB: Array, dq: Array) -> Array:
    """C(q, q̇) q̇ : (..., n) = Σ_jk c_ijk q̇_j q̇_k, straight from dB : (..., k, i, j).

    Equals Ḃ q̇ − ½ ∂(q̇ᵀ B q̇)/∂q (eq. 2.41); used where the matrix C itself is not needed.
    """
    first = np.einsum("...kij,...k,...j->...i", dB, dq, dq)
    second = np.einsum("...ijk,...j,...k->...i", dB, dq, dq)
    return first - 0.5 * second
