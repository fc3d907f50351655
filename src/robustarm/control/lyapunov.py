"""The error system of §3.2 and its Lyapunov matrix Q (eq. 3.19–3.24)."""

from __future__ import annotations

import numpy as np

from robustarm.types import Array


def _solve_continuous_lyapunov(a: Array, q: Array) -> Array:
    """X with A X + X Aᵀ = Q, as ``scipy.linalg.solve_continuous_lyapunov``, by its Kronecker
    form (A ⊗ I + I ⊗ A) vec X = vec Q and one LU solve (LAPACK's, through NumPy).

    The error systems here are 2n × 2n with n ≤ 7 or so: a 196 × 196 solve at most, well
    within what an LU takes exactly, and it spares a run SciPy's import (0.25–0.3 s of the first
    run in a fresh process, where the run itself takes 40 ms). The test holds it to SciPy's
    Bartels–Stewart to 1e-12. Larger systems go to SciPy."""
    a, q = np.asarray(a, dtype=float), np.asarray(q, dtype=float)
    m = a.shape[0]
    if m > 32:  # a (m², m²) system: SciPy's O(m³) method instead
        from scipy.linalg import solve_continuous_lyapunov

        return np.asarray(solve_continuous_lyapunov(a, q))
    eye = np.eye(m)
    kron = np.kron(a, eye) + np.kron(eye, a)
    return np.linalg.solve(kron, q.reshape(-1)).reshape(m, m)


def error_system(Kp: Array, Kd: Array) -> tuple[Array, Array]:
    """H̃ = H − D K = [[0, I], [−K_P, −K_D]] : (2n, 2n) and D = [0; I] : (2n, n) (eq. 3.19–3.21)."""
    Kp, Kd = np.asarray(Kp, dtype=float), np.asarray(Kd, dtype=float)
    n = Kp.shape[0]
    H_tilde = np.block([[np.zeros((n, n)), np.eye(n)], [-Kp, -Kd]])
    D = np.vstack([np.zeros((n, n)), np.eye(n)])
    return H_tilde, D


def lyapunov_matrix(Kp: Array, Kd: Array, P: Array) -> Array:
    """Q solving H̃ᵀ Q + Q H̃ = −P (eq. 3.24) : (2n, 2n).

    This is MATLAB's ``Q = lyap(H_tilde', P)`` used by the seed (§3.2.2). Raises ValueError
    when H̃ is not Hurwitz or P is not symmetric positive definite, since Q is then not the
    positive definite matrix the Lyapunov argument needs.
    """
    H_tilde, _ = error_system(Kp, Kd)
    P = np.asarray(P, dtype=float)
    if P.shape != H_tilde.shape:
        raise ValueError(f"P has shape {P.shape}: expected {H_tilde.shape}")
    if not np.allclose(P, P.T) or np.linalg.eigvalsh(P).min() <= 0:
        raise ValueError("P must be symmetric positive definite")
    if np.linalg.eigvals(H_tilde).real.max() >= 0:
        raise ValueError("H̃ is not Hurwitz: K_P and K_D must be positive definite")
    Q = _solve_continuous_lyapunov(H_tilde.T, -P)
    return 0.5 * (Q + Q.T)
