"""The physical fit's derivative: ∂π/∂θ of the log-Cholesky parametrisation, by finite
differences, for a tree (the Panda: 7 bodies, armatures, friction)."""

from __future__ import annotations

import numpy as np

from robustarm.models.regressors import FrictionTerms
from robustarm.models.robots import load_robot
from robustarm.workflows.identify.physical import (
    body_parameters,
    pseudo_inertia,
    tree_parametrisation,
)


def test_the_jacobian_is_the_derivative_of_pi() -> None:
    param = tree_parametrisation(load_robot("panda"), FrictionTerms())
    rng = np.random.default_rng(1)
    theta = param.theta0 + 0.1 * rng.standard_normal(param.theta0.size)
    h = 1e-6
    columns = [(param.pi(theta + h * e) - param.pi(theta - h * e)) / (2 * h)
               for e in np.eye(theta.size)]  # fmt: skip
    numeric = np.column_stack(columns)
    assert np.abs(param.jacobian(theta) - numeric).max() <= 1e-8 * np.abs(numeric).max()


def test_body_parameters_inverts_pseudo_inertia_one_body_or_a_stack() -> None:
    rng = np.random.default_rng(2)
    bodies = rng.standard_normal((5, 10))
    J = np.stack([pseudo_inertia(b) for b in bodies])
    np.testing.assert_allclose(body_parameters(J), bodies, atol=1e-14)
    np.testing.assert_allclose(body_parameters(J[3]), bodies[3], atol=1e-14)
