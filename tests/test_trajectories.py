from __future__ import annotations

import numpy as np
import pytest

from robustarm.trajectories import Hold, Quintic, Sinusoid, seed_reference


def _numeric_derivative(f, t: np.ndarray, h: float = 1e-5) -> np.ndarray:
    return (f(t + h) - f(t - h)) / (2 * h)


@pytest.mark.parametrize(
    "trajectory",
    [
        seed_reference(),
        Sinusoid((0.1, 0.2, 0.3), (1.0, -0.5, 2.0), (3.0, 1.0, 0.5), (0.1, 0, 2)),
        Quintic((0.5, 1.5, 3.0), ((0, 0), (1, -1), (0.5, 2))),
    ],
)
def test_derivatives_are_consistent(trajectory) -> None:
    t = np.linspace(0.013, 3.987, 97)  # away from the quintic's waypoints, where jerk jumps
    ref = trajectory(t)
    assert ref.q.shape == (97, trajectory.n)
    np.testing.assert_allclose(_numeric_derivative(lambda s: trajectory(s).q, t), ref.dq, atol=1e-6)
    np.testing.assert_allclose(
        _numeric_derivative(lambda s: trajectory(s).dq, t), ref.ddq, atol=1e-5
    )


def test_seed_reference_values() -> None:
    ref = seed_reference()
    r0 = ref(0.0)
    np.testing.assert_allclose(r0.q, [np.pi / 4, np.pi / 2])
    np.testing.assert_allclose(r0.dq, [0, 0], atol=1e-15)
    r1 = ref(1.0)  # q_d1 = π/4 + 0.5 (1 − cos(π/2)), q_d2 = π/2 + 0.25 (1 − cos π)
    np.testing.assert_allclose(r1.q, [np.pi / 4 + 0.5, np.pi / 2 + 0.5])
    assert ref(2.0).q[0] == pytest.approx(np.pi / 4 + 1.0)


def test_quintic_rests_at_waypoints_and_holds() -> None:
    path = Quintic((1.0, 2.0), ((0.0, 1.0), (1.0, -1.0)))
    for t, q in [(0.0, [0, 1]), (1.0, [0, 1]), (2.0, [1, -1]), (5.0, [1, -1])]:
        ref = path(t)
        np.testing.assert_allclose(ref.q, q, atol=1e-12)
        np.testing.assert_allclose(ref.dq, 0, atol=1e-12)
        np.testing.assert_allclose(ref.ddq, 0, atol=1e-9)


def test_hold_is_constant() -> None:
    ref = Hold((0.5, -0.2))(np.array([0.0, 1.0]))
    np.testing.assert_array_equal(ref.q, [[0.5, -0.2], [0.5, -0.2]])
    assert not ref.dq.any() and not ref.ddq.any()


def test_bad_trajectories() -> None:
    with pytest.raises(ValueError, match="amplitude"):
        Sinusoid((0, 0), (1,), (1, 1))
    with pytest.raises(ValueError, match="increasing"):
        Quintic((1.0, 1.0), ((0,), (1,)))


@pytest.mark.parametrize("shape", [(), (1,), (10001,), (7, 5), (0,)])
def test_sinusoid_is_its_formula_bit_for_bit_and_c_contiguous(shape: tuple[int, ...]) -> None:
    # The evaluation is joint-major for speed; each element must still be exactly
    # offset + A cos(ωt + φ), (−A ω) sin(ωt + φ), (−A ω²) cos(ωt + φ), time-major (..., n).
    traj = Sinusoid(
        offset=(0.1, -0.2, 0.3), amplitude=(0.5, 0.1, 2.0), omega=(1.3, 7.0, 0.2),
        phase=(0.3, 1.0, -2.0),
    )  # fmt: skip
    t = np.random.default_rng(3).uniform(0.0, 10.0, size=shape)
    A, w, phi = np.array(traj.amplitude), np.array(traj.omega), np.array(traj.phase)
    angle = w * t[..., None] + phi
    expected = (np.array(traj.offset) + A * np.cos(angle), -A * w * np.sin(angle),
                -A * w**2 * np.cos(angle))  # fmt: skip
    for got, want in zip(traj(t), expected, strict=True):
        assert got.shape == (*shape, 3) and got.flags["C_CONTIGUOUS"]
        assert np.array_equal(got, want)
