"""Y π = τ for every model family, friction and offsets included (eq. 2.48, 2.68)."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.models.base import inverse_dynamics
from robustarm.models.closed_form.scara import ScaraArm
from robustarm.models.closed_form.two_link import TwoLinkArm, TwoLinkParams
from robustarm.models.friction import Friction
from robustarm.models.lagrange import LagrangianChain
from robustarm.models.regressors import FrictionTerms, friction_values, model_regressor
from robustarm.models.robots import load_robot


def _models() -> dict[str, object]:
    motors = TwoLinkParams(k_r1=100, k_r2=50, m_m1=5, m_m2=4, I_m1=0.01, I_m2=0.02, m_p=2.0)
    return {
        "two_link": TwoLinkArm(motors, Friction((3.0, 2.0), (1.0, 0.5))),
        "scara": ScaraArm(joint_friction=Friction((0.1, 0.2, 0.3, 0.4), (0.5, 0.6, 0.7, 0.8))),
        "lagrange_two_link": LagrangianChain.two_link(
            motors, joint_friction=Friction((1, 2), (3, 4))
        ),
        "lagrange_scara": LagrangianChain.scara(),
        "panda": load_robot("panda"),
        "scara_pinocchio": load_robot("scara_pinocchio"),
    }


@pytest.mark.parametrize("name", list(_models()))
def test_regressor_times_parameters_is_inverse_dynamics(name: str) -> None:
    model = _models()[name]
    rng = np.random.default_rng(3)
    n = model.n  # type: ignore[attr-defined]
    q, dq, ddq = (rng.normal(0, s, (5, n)) for s in (1.0, 2.0, 3.0))
    terms = FrictionTerms()
    reg = model_regressor(model)  # type: ignore[arg-type]
    Y = reg.full(q, dq, ddq, terms)
    pi = np.concatenate([reg.pi, friction_values(model, terms)])  # type: ignore[arg-type]
    assert Y.shape == (5, n, len(reg.names) + 2 * n)
    tau = inverse_dynamics(model, q, dq, ddq)  # type: ignore[arg-type]
    np.testing.assert_allclose(Y @ pi, tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())


def test_offset_and_smooth_coulomb_columns() -> None:
    terms = FrictionTerms(viscous=False, smooth=0.01, offset=True)
    dq = np.array([[0.02, -1.0]])
    F = terms.columns(dq)
    assert terms.names(2) == ("Fs_1", "Fs_2", "off_1", "off_2")
    np.testing.assert_allclose(F[0], [[np.tanh(2.0), 0, 1, 0], [0, np.tanh(-100.0), 0, 1]])
    with pytest.raises(ValueError, match="smooth"):
        FrictionTerms(smooth=-1.0)
