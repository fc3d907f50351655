"""The closed-form two-link arm (§2.2): its properties of §2.1–2.2 on random states (the
conformance checks of every model are in test_conformance.py)."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.models import (
    Friction,
    TwoLinkArm,
    TwoLinkParams,
    christoffel_coriolis,
    forward_dynamics,
    inverse_dynamics,
    mass_matrix_rate,
)
from robustarm.models.closed_form import two_link


def _random_state(rng: np.random.Generator, size: int = 50) -> tuple[np.ndarray, ...]:
    return (
        rng.uniform(-np.pi, np.pi, (size, 2)),
        rng.normal(0, 2, (size, 2)),
        rng.normal(0, 3, (size, 2)),
    )


def test_regressor_times_parameters_is_torque(motors_on: TwoLinkArm, rng) -> None:
    q, dq, ddq = _random_state(rng)
    tau = inverse_dynamics(motors_on, q, dq, ddq)
    Y = motors_on.regressor(q, dq, ddq)
    assert Y.shape == (50, 2, 8)
    np.testing.assert_allclose(Y @ motors_on.parameter_vector(), tau, rtol=1e-12, atol=1e-9)


def test_regressor_does_not_depend_on_dynamic_parameters(rng) -> None:
    q, dq, ddq = _random_state(rng)
    light = TwoLinkArm(TwoLinkParams(m_l1=1, m_l2=2, I_l1=0.1, I_l2=0.2))
    np.testing.assert_array_equal(light.regressor(q, dq, ddq), TwoLinkArm().regressor(q, dq, ddq))


def test_christoffel_from_differentiation_equals_closed_form(motors_on, rng) -> None:
    q, dq, _ = _random_state(rng)
    numeric = christoffel_coriolis(motors_on.mass_matrix, q, dq)
    np.testing.assert_allclose(numeric, motors_on.coriolis(q, dq), atol=1e-8)


def test_bdot_minus_2c_is_skew(motors_on, rng) -> None:
    q, dq, _ = _random_state(rng)
    N = mass_matrix_rate(motors_on.mass_matrix, q, dq) - 2 * motors_on.coriolis(q, dq)
    np.testing.assert_allclose(N, -np.swapaxes(N, -1, -2), atol=1e-8)
    # eq. 2.55 for any C would hold; the skew property is specific to the Christoffel form:
    wrong_C = motors_on.coriolis(q, dq) + 0.5 * np.eye(2)
    N_wrong = mass_matrix_rate(motors_on.mass_matrix, q, dq) - 2 * wrong_C
    assert np.abs(N_wrong + np.swapaxes(N_wrong, -1, -2)).max() > 0.5


def test_seed_values_and_a2_independence() -> None:
    params = TwoLinkParams()
    assert (params.a1, params.l1, params.m_l1, params.I_l1, params.g) == (1, 0.5, 50, 10, 9.81)
    q = np.array([0.3, -1.1])
    # With l fixed, a2 does not enter eq. 2.69 at all.
    a = TwoLinkArm()
    b = TwoLinkArm().replace(a2=0.7)
    np.testing.assert_array_equal(a.mass_matrix(q), b.mass_matrix(q))
    np.testing.assert_array_equal(a.gravity(q), b.gravity(q))
    # b22 = I_l2 + m_l2 l2² = 10 + 50·0.25; b11 at q2 = 0: 10 + 12.5 + 10 + 50 (1 + 0.25 + 1).
    B0 = a.mass_matrix(np.zeros(2))
    np.testing.assert_allclose(B0, [[145.0, 47.5], [47.5, 22.5]])


def test_gravity_acts_along_minus_y() -> None:
    arm = TwoLinkArm()
    # Arm stretched along +x: gravity torque pulls it down (positive τ needed to hold it).
    np.testing.assert_allclose(arm.gravity(np.zeros(2)), [(25 + 50 + 25) * 9.81, 25 * 9.81])
    # Pointing straight up: no gravity torque.
    np.testing.assert_allclose(arm.gravity(np.array([np.pi / 2, 0.0])), [0, 0], atol=1e-12)


def test_gravity_is_gradient_of_potential(motors_on, rng) -> None:
    q = rng.uniform(-np.pi, np.pi, (20, 2))
    h = 1e-6
    grad = np.stack(
        [
            (motors_on.potential_energy(q + h * e) - motors_on.potential_energy(q - h * e))
            / (2 * h)
            for e in np.eye(2)
        ],
        axis=-1,
    )
    np.testing.assert_allclose(grad, motors_on.gravity(q), rtol=1e-7, atol=1e-6)


def test_forward_inverse_identity_with_friction(rng) -> None:
    arm = TwoLinkArm(joint_friction=Friction(viscous=(2.0, 1.0), coulomb=(0.5, 0.3)))
    q, dq, ddq = _random_state(rng)
    tau = inverse_dynamics(arm, q, dq, ddq)
    np.testing.assert_allclose(forward_dynamics(arm, q, dq, tau), ddq, atol=1e-10)
    np.testing.assert_allclose(arm.friction(dq), [2.0, 1.0] * dq + [0.5, 0.3] * np.sign(dq))


def test_batch_of_arms_equals_single_arms(rng) -> None:
    """The kernels broadcast over a batch of parameter vectors: one code path for both."""
    arms = [TwoLinkArm(TwoLinkParams(a1=a, m_l2=m)) for a, m in [(0.5, 10), (1.0, 50), (2, 5)]]
    theta = np.stack([arm.theta for arm in arms])
    q, dq, _ = _random_state(rng, size=3)
    B = two_link.mass_matrix(theta, q)
    C = two_link.coriolis(theta, q, dq)
    g = two_link.gravity(theta, q)
    for i, arm in enumerate(arms):
        np.testing.assert_array_equal(B[i], arm.mass_matrix(q[i]))
        np.testing.assert_array_equal(C[i], arm.coriolis(q[i], dq[i]))
        np.testing.assert_array_equal(g[i], arm.gravity(q[i]))


@pytest.mark.parametrize("bad", [{"a1": -1.0}, {"m_l1": float("nan")}])
def test_bad_parameters_are_rejected(bad) -> None:
    with pytest.raises(ValueError, match=next(iter(bad))):
        TwoLinkParams(**bad)


def test_tip_payload_is_a_point_mass_on_link_2(rng) -> None:
    """m_p at distance a2 on link 2 = link 2 with mass, centre of mass and inertia updated by the
    parallel-axis theorem."""
    p = TwoLinkParams(a2=0.9, m_p=1.5)
    m2 = p.m_l2 + p.m_p
    l2 = (p.m_l2 * p.l2 + p.m_p * p.a2) / m2
    I2 = p.I_l2 + p.m_l2 * (p.l2 - l2) ** 2 + p.m_p * (p.a2 - l2) ** 2
    lumped = TwoLinkArm(TwoLinkParams(a2=0.9, m_l2=m2, l2=l2, I_l2=I2))
    loaded = TwoLinkArm().replace(a2=0.9).with_payload(1.5)
    q, dq, ddq = _random_state(rng)
    np.testing.assert_allclose(loaded.mass_matrix(q), lumped.mass_matrix(q), rtol=1e-13)
    np.testing.assert_allclose(loaded.coriolis(q, dq), lumped.coriolis(q, dq), atol=1e-12)
    np.testing.assert_allclose(loaded.gravity(q), lumped.gravity(q), rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(
        loaded.regressor(q, dq, ddq) @ loaded.parameter_vector(),
        inverse_dynamics(loaded, q, dq, ddq),
        rtol=1e-12,
        atol=1e-9,
    )


def test_forward_kinematics_of_the_two_link() -> None:
    arm = TwoLinkArm().replace(a1=1.0, a2=0.5)
    P = arm.joint_positions(np.array([np.pi / 2, -np.pi / 2]))
    np.testing.assert_allclose(P, [[0, 0, 0], [0, 1, 0], [0.5, 1, 0]], atol=1e-12)
    assert arm.joint_positions(np.zeros((7, 2))).shape == (7, 3, 3)
