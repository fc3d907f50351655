"""The laws' arithmetic: computed torque, the unit vector and its boundary layer, the ρ laws,
V̇ from the plant's acceleration (the conformance suite of every controller is in
test_conformance.py)."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.control import (
    AdaptiveRho,
    BoundRho,
    ComputedTorque,
    FixedRho,
    RobustInverseDynamics,
    unit_vector_term,
)
from robustarm.models import TwoLinkArm, inverse_dynamics
from robustarm.plant import Plant
from robustarm.trajectories import seed_reference

MODEL = TwoLinkArm().replace(a1=0.5, a2=0.7)
PLANT = Plant(TwoLinkArm())


def test_computed_torque_is_inverse_dynamics_of_y() -> None:
    arm = TwoLinkArm()
    ct = ComputedTorque(arm, [49, 64], [28, 48])
    ref = seed_reference()(0.4)
    q, dq = np.array([0.5, 1.0]), np.array([0.2, -0.1])
    tau, state = ct(0.4, q, dq, ref, ct.init(q, dq, ref))
    y = ref.ddq + np.diag([28, 48]) @ (ref.dq - dq) + np.diag([49, 64]) @ (ref.q - q)
    np.testing.assert_allclose(state.y, y)
    np.testing.assert_allclose(tau, inverse_dynamics(arm, q, dq, y))


def test_unit_vector_and_boundary_layer() -> None:
    z = np.array([0.03, -0.04])  # ‖z‖ = 0.05
    np.testing.assert_allclose(unit_vector_term(z, 10.0, 0.0), 10 * z / 0.05)  # eq. 3.26
    np.testing.assert_allclose(unit_vector_term(z, 10.0, 0.07), 10 * z / 0.07)  # inside the layer
    np.testing.assert_allclose(unit_vector_term(z, 10.0, 0.01), 10 * z / 0.05)  # outside
    np.testing.assert_array_equal(unit_vector_term(np.zeros(2), 10.0, 0.0), [0, 0])
    assert np.linalg.norm(unit_vector_term(z, 7.0, 0.0)) == pytest.approx(7.0)


def test_rho_laws() -> None:
    adaptive = AdaptiveRho(rate=1000, rho0=2.0)
    assert adaptive.initial() == 2.0
    seen = {"xi_norm": 1, "z_norm": 1, "K_norm": 1, "dt": 1e-3}
    assert adaptive.update(2.0, Vdot=0.5, **seen) == pytest.approx(3.0)
    assert adaptive.update(2.0, Vdot=-0.5, **seen) == 2.0
    bound = BoundRho(alpha=0.5, Q_M=2.0, Phi=10.0, B_M=0.1)
    # eq. 3.34: (α Q_M + α‖K‖‖ξ‖ + B_M Φ) / (1 − α)
    assert bound.update(0, xi_norm=2.0, z_norm=0, K_norm=3.0, Vdot=0, dt=0) == pytest.approx(
        (0.5 * 2 + 0.5 * 3 * 2 + 0.1 * 10) / 0.5
    )
    with pytest.raises(ValueError, match="alpha"):
        BoundRho(alpha=1.0, Q_M=1, Phi=1, B_M=1)


def test_vdot_from_plant_acceleration_matches_the_definition() -> None:
    c = RobustInverseDynamics(MODEL, [49, 68], [15, 28], AdaptiveRho(1000))
    ref_fn = seed_reference()
    q, dq = np.array([0.1, 0.2]), np.array([0.3, -0.3])
    state = c.init(q, dq, ref_fn(0.0))
    ref = ref_fn(0.0)
    _tau, state = c(
        0.0, q, dq, ref, state, plant_acceleration=lambda u: PLANT.acceleration(q, dq, u)
    )
    # V̇ = 2 ξᵀ Q ξ̇ with ξ̇ = [q̃̇; q̈_d − q̈] under the torque of the current ρ (here ρ(0) = 0).
    xi = np.concatenate([ref.q - q, ref.dq - dq])
    tau0 = inverse_dynamics(
        MODEL, q, dq, ref.ddq + np.diag([15, 28]) @ xi[2:] + np.diag([49, 68]) @ xi[:2]
    )
    xi_dot = np.concatenate([xi[2:], ref.ddq - PLANT.acceleration(q, dq, tau0)])
    assert state.Vdot == pytest.approx(2 * xi @ c.Q @ xi_dot)
    assert pytest.approx(xi @ c.Q @ xi) == state.V
    np.testing.assert_allclose(state.z, (c.Q @ xi)[2:])
    with pytest.raises(ValueError, match="plant_acceleration"):
        c(0.001, q, dq, ref, state)


def test_bad_gains_are_rejected() -> None:
    with pytest.raises(ValueError, match="Kp"):
        ComputedTorque(MODEL, [49, -1], [15, 28])
    with pytest.raises(ValueError, match="Kd"):
        ComputedTorque(MODEL, [49, 68], [15, 28, 3])
    with pytest.raises(ValueError, match="epsilon"):
        RobustInverseDynamics(MODEL, [49, 68], [15, 28], FixedRho(1), epsilon=-1)
