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
