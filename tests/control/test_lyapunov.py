from __future__ import annotations

import numpy as np
import pytest

from robustarm.control import error_system, lyapunov_matrix

# The seed's printed Q (§3.2.2), from MATLAB's lyap(H_TILDA', P).
SEED_Q = np.array(
    [
        [1.8197, 0, 0.0102, 0],
        [0, 1.4380, 0, 0.0074],
        [0.0102, 0, 0.0340, 0],
        [0, 0.0074, 0, 0.0181],
    ]
)


def test_q_matches_the_seed() -> None:
    Q = lyapunov_matrix(np.diag([49.0, 68.0]), np.diag([15.0, 28.0]), np.eye(4))
    np.testing.assert_allclose(np.round(Q, 4), SEED_Q, atol=1e-12)


def test_q_solves_eq_3_24_and_is_positive_definite(rng) -> None:
    Kp, Kd = np.diag([4.0, 9.0, 16.0]), np.diag([3.0, 5.0, 7.0])
    A = rng.normal(size=(6, 6))
    P = A @ A.T + np.eye(6)
    Q = lyapunov_matrix(Kp, Kd, P)
    H, D = error_system(Kp, Kd)
    np.testing.assert_allclose(H.T @ Q + Q @ H, -P, atol=1e-10)
    assert np.linalg.eigvalsh(Q).min() > 0
    assert D.shape == (6, 3)


def test_unstable_gains_are_rejected() -> None:
    with pytest.raises(ValueError, match="Hurwitz"):
        lyapunov_matrix(np.diag([-1.0, 1.0]), np.eye(2), np.eye(4))
    with pytest.raises(ValueError, match="positive definite"):
        lyapunov_matrix(np.eye(2), np.eye(2), -np.eye(4))


def test_the_kronecker_solve_equals_scipys_bartels_stewart() -> None:
    """robustarm solves H̃ᵀQ + QH̃ = −P by its Kronecker form (no SciPy import on a run's path):
    equal to SciPy's solver to 1e-12 over random gains and weights up to 7 joints, with a
    residual no larger than SciPy's own."""
    from scipy.linalg import solve_continuous_lyapunov

    from robustarm.control.lyapunov import _solve_continuous_lyapunov, error_system

    rng = np.random.default_rng(0)
    for n in (1, 2, 4, 7):
        for _ in range(10):
            Kp, Kd = np.diag(rng.uniform(1, 3000, n)), np.diag(rng.uniform(0.5, 200, n))
            A = error_system(Kp, Kd)[0].T
            P = -np.diag(np.concatenate([rng.uniform(0.3, 1e4, n), np.ones(n)]))
            ours, theirs = _solve_continuous_lyapunov(A, P), solve_continuous_lyapunov(A, P)
            np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12 * np.abs(theirs).max())
            scale = np.abs(A).max() * np.abs(theirs).max()
            residual = [np.abs(A @ X + X @ A.T - P).max() / scale for X in (ours, theirs)]
            assert residual[0] <= max(residual[1], 1e-15)
