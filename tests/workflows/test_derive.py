"""The symbolic derivation (§2.1–2.2): eq. 2.69–2.71 recovered, τ = Y π, the compiled model
against the numeric chain and the closed form, and the printed text."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy as sp

from robustarm.models import TwoLinkArm, TwoLinkParams, inverse_dynamics
from robustarm.models.base_parameters import base_parameters
from robustarm.models.conformance import check_model
from robustarm.models.lagrange import LagrangianChain
from robustarm.models.lagrange.motor_scara import MotorScaraParams
from robustarm.workflows.derive import compiled_model, derive, derive_text, generic_base_parameters

MOTORS = TwoLinkParams(k_r1=100, k_r2=100, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01)


def _seed_symbols():
    names = "a1 a2 l1 l2 m_l1 m_l2 I_l1 I_l2 k_r1 k_r2 m_m1 m_m2 I_m1 I_m2 g"
    return sp.symbols(names, real=True)


def _to_canonical(expr: sp.Expr) -> sp.Expr:
    """An expression in cos(q_i), sin(q_i) (angle sums allowed) → the derivation's c_i, s_i."""
    v = derive("two_link").chain.variables
    expr = sp.expand_trig(sp.expand(expr))
    subs = {sp.cos(v.q[i]): c for i, c in v.cos.items()}
    subs.update({sp.sin(v.q[i]): s for i, s in v.sin.items()})
    return v.reduce(expr.subs(subs))


def _seed_eq_2_69() -> sp.Matrix:
    """τ1, τ2 of eq. 2.69, typed from the seed."""
    a1, _a2, l1, l2, m1, m2, I1, I2, kr1, kr2, _mm1, mm2, Im1, Im2, g = _seed_symbols()
    v = derive("two_link").chain.variables
    (q1, q2), (dq1, dq2), (dd1, dd2) = v.q, v.dq, v.ddq
    c1, c2, s2, c12 = sp.cos(q1), sp.cos(q2), sp.sin(q2), sp.cos(q1 + q2)
    b11 = I1 + m1 * l1**2 + kr1**2 * Im1 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    b11 += Im2 + mm2 * a1**2
    b12 = I2 + m2 * (l2**2 + a1 * l2 * c2) + kr2 * Im2
    b22 = I2 + m2 * l2**2 + kr2**2 * Im2
    tau1 = (
        b11 * dd1 + b12 * dd2 - 2 * m2 * a1 * l2 * s2 * dq1 * dq2 - m2 * a1 * l2 * s2 * dq2**2
        + (m1 * l1 + mm2 * a1 + m2 * a1) * g * c1 + m2 * l2 * g * c12
    )  # fmt: skip
    tau2 = b12 * dd1 + b22 * dd2 + m2 * a1 * l2 * s2 * dq1**2 + m2 * l2 * g * c12
    return sp.Matrix([tau1, tau2])


def _seed_eq_2_70_71() -> tuple[sp.Matrix, sp.Matrix]:
    a1, a2, l1, l2, m1, m2, I1, I2, kr1, kr2, _mm1, mm2, Im1, Im2, g = _seed_symbols()
    v = derive("two_link").chain.variables
    (q1, q2), (dq1, dq2), (dd1, dd2) = v.q, v.dq, v.ddq
    c1, c2, s2, c12 = sp.cos(q1), sp.cos(q2), sp.sin(q2), sp.cos(q1 + q2)
    pi = sp.Matrix(
        [m1 + mm2, m1 * (l1 - a1), I1 + m1 * (l1 - a1) ** 2 + Im2, Im1,
         m2, m2 * (l2 - a2), I2 + m2 * (l2 - a2) ** 2, Im2]
    )  # fmt: skip
    Y = sp.Matrix(
        [
            [
                a1**2 * dd1 + a1 * g * c1,
                2 * a1 * dd1 + g * c1,
                dd1,
                kr1**2 * dd1,
                (a1**2 + 2 * a1 * a2 * c2 + a2**2) * dd1 + (a1 * a2 * c2 + a2**2) * dd2
                - 2 * a1 * a2 * s2 * dq1 * dq2 - a1 * a2 * s2 * dq2**2
                + a1 * g * c1 + a2 * g * c12,
                (2 * a1 * c2 + 2 * a2) * dd1 + (a1 * c2 + 2 * a2) * dd2 - 2 * a1 * s2 * dq1 * dq2
                - a1 * s2 * dq2**2 + g * c12,
                dd1 + dd2,
                kr2 * dd2,
            ],
            [
                0, 0, 0, 0,
                (a1 * a2 * c2 + a2**2) * dd1 + a2**2 * dd2 + a1 * a2 * s2 * dq1**2 + a2 * g * c12,
                (a1 * c2 + 2 * a2) * dd1 + 2 * a2 * dd2 + a1 * s2 * dq1**2 + g * c12,
                dd1 + dd2,
                kr2 * dd1 + kr2**2 * dd2,
            ],
        ]
    )  # fmt: skip
    return pi, Y


@pytest.mark.slow
def test_symbolic_two_link_torque_is_eq_2_69() -> None:
    d = derive("two_link")
    difference = d.dynamics.tau - _seed_eq_2_69().applyfunc(_to_canonical)
    assert difference.applyfunc(d.chain.variables.reduce) == sp.zeros(2, 1)
    # ... and sympy's own simplify agrees, in cos/sin form.
    as_functions = d.dynamics.tau.applyfunc(d.chain.variables.to_functions)
    assert (as_functions - _seed_eq_2_69()).applyfunc(sp.simplify) == sp.zeros(2, 1)


@pytest.mark.slow
def test_derived_regressor_and_parameters_are_eq_2_70_71() -> None:
    reg = derive("two_link").regressor
    pi, Y = _seed_eq_2_70_71()
    assert reg.names == ("m_1", "mx_1", "Izz_1", "Im_1", "m_2", "mx_2", "Izz_2", "Im_2")
    assert reg.full_size == 22
    assert (reg.pi - pi).applyfunc(sp.expand) == sp.zeros(8, 1)
    assert reg.Y - Y.applyfunc(_to_canonical) == sp.zeros(2, 8)


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["two_link", "scara"])
def test_symbolic_regressor_times_parameters_is_torque(robot: str) -> None:
    d = derive(robot)
    residual = d.regressor.Y * d.regressor.pi - d.dynamics.tau
    assert d.chain.reduce(residual) == sp.zeros(d.chain.n, 1)


@pytest.mark.slow
def test_compiled_two_link_equals_the_closed_form(rng) -> None:
    closed, compiled = TwoLinkArm(MOTORS), compiled_model("two_link", MOTORS)
    q, dq, ddq = (
        rng.uniform(-np.pi, np.pi, (50, 2)),
        rng.normal(0, 2, (50, 2)),
        rng.normal(0, 3, (50, 2)),
    )
    np.testing.assert_allclose(compiled.mass_matrix(q), closed.mass_matrix(q), atol=1e-10)
    np.testing.assert_allclose(compiled.coriolis(q, dq), closed.coriolis(q, dq), atol=1e-10)
    np.testing.assert_allclose(compiled.gravity(q), closed.gravity(q), atol=1e-10)
    np.testing.assert_allclose(compiled.potential_energy(q), closed.potential_energy(q), atol=1e-10)
    np.testing.assert_allclose(
        compiled.regressor(q, dq, ddq), closed.regressor(q, dq, ddq), atol=1e-10
    )
    np.testing.assert_allclose(compiled.parameter_vector(), closed.parameter_vector(), atol=1e-12)
    np.testing.assert_allclose(
        inverse_dynamics(compiled, q, dq, ddq), inverse_dynamics(closed, q, dq, ddq), atol=1e-9
    )


@pytest.mark.slow
def test_compiled_scara_equals_the_numeric_chain(rng) -> None:
    """Two independent implementations of §2.1: sympy (eq. 2.34 symbolically) and numpy."""
    p = MotorScaraParams()
    compiled, numeric = compiled_model("scara", p), LagrangianChain.motor_scara(p)
    q, dq, ddq = (
        rng.uniform(-np.pi, np.pi, (50, 4)),
        rng.normal(0, 2, (50, 4)),
        rng.normal(0, 3, (50, 4)),
    )
    np.testing.assert_allclose(compiled.mass_matrix(q), numeric.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(compiled.coriolis(q, dq), numeric.coriolis(q, dq), atol=1e-12)
    np.testing.assert_allclose(compiled.gravity(q), numeric.gravity(q), atol=1e-12)
    np.testing.assert_allclose(
        compiled.potential_energy(q), numeric.potential_energy(q), atol=1e-12
    )
    tau = inverse_dynamics(numeric, q, dq, ddq)
    np.testing.assert_allclose(
        compiled.regressor(q, dq, ddq) @ compiled.parameter_vector(), tau, atol=1e-10
    )


@pytest.mark.slow
def test_compiled_model_passes_the_conformance_checks(rng) -> None:
    report = check_model(compiled_model("scara", MotorScaraParams()), rng=rng)
    assert report.failures() == [], report


def test_compiled_kernels_broadcast(rng) -> None:
    model = compiled_model("two_link", MOTORS)
    q = rng.uniform(-np.pi, np.pi, (3, 5, 2))
    assert model.mass_matrix(q).shape == (3, 5, 2, 2)
    assert model.gravity(q).shape == (3, 5, 2)
    assert model.potential_energy(q).shape == (3, 5)
    assert model.mass_matrix(q[0, 0]).shape == (2, 2)


def test_base_parameters_of_the_derivation_match_the_seed_regressor(motors_on, rng) -> None:
    """5 of 8, whether from the seed's Y (eq. 2.71, k_r = 100) or the derived Y at generic
    values; the representatives are the classical ones (π2 = mx_1, π3 = Izz_1, π6, π7, π8)."""
    seed_rank = base_parameters(motors_on.regressor, 2, rng=rng).rank
    derived = generic_base_parameters("two_link", rng=rng)
    assert derived.rank == seed_rank == 5
    assert derived.independent == (1, 2, 5, 6, 7)
    compiled = compiled_model("two_link", MOTORS)
    assert base_parameters(compiled.regressor, 2, rng=rng).rank == 5


def test_unmodelled_fields_must_be_zero() -> None:
    with pytest.raises(ValueError, match="m_p"):
        compiled_model("two_link", dataclasses.replace(MOTORS, m_p=1.0))
    with pytest.raises(ValueError, match="expected one of"):
        derive("puma")


@pytest.mark.slow
def test_text_reads_as_eq_2_69() -> None:
    text = derive_text("two_link", latex=False)
    assert (
        "tau1 = (I_l1 + I_l2 + I_m1*k_r1**2 + I_m2 + a1**2*m_m2 + l1**2*m_l1 + m_l2*(a1**2 + "
        "2*a1*c2*l2 + l2**2))*ddq1 + (I_l2 + I_m2*k_r2 + m_l2*(a1*c2*l2 + l2**2))*ddq2 - "
        "2*a1*l2*m_l2*s2*dq1*dq2 - a1*l2*m_l2*s2*dq2**2 + c1*g*(a1*m_l2 + a1*m_m2 + l1*m_l1) + "
        "c12*g*l2*m_l2\n" in text
    )
    assert (
        "tau2 = (I_l2 + I_m2*k_r2 + m_l2*(a1*c2*l2 + l2**2))*ddq1 + (I_l2 + I_m2*k_r2**2 + "
        "l2**2*m_l2)*ddq2 + a1*l2*m_l2*s2*dq1**2 + c12*g*l2*m_l2\n" in text
    )
    assert "c_112 = c_121 = -a1*l2*m_l2*s2" in text
    assert "pi1 = m_l1 + m_m2" in text and "pi3 = I_l1 + I_m2 + m_l1*(-a1 + l1)**2" in text
    assert "y28 = ddq1*k_r2 + ddq2*k_r2**2" in text
    assert "Base parameters: 5 of 8" in text


@pytest.mark.slow
def test_latex_output() -> None:
    text = derive_text("two_link", latex=True)
    assert text.count(r"\begin{align*}") == 6
    assert r"b_{12} = b_{21} &= I_{l2} + I_{m2} k_{r2} + m_{l2} \left(a_{1} c_{2} \ell_{2}" in text
    assert r"\ddot{\vartheta}_{1}" in text and r"\tau_{2} &=" in text


@pytest.mark.slow
def test_scara_text() -> None:
    text = derive_text("scara", latex=False)
    assert "b33 = I_m3*k_r3**2 + m_l3 + m_l4 + m_m4" in text
    assert "g3 = g*(m_l3 + m_l4 + m_m4)" in text
    assert "q3 [m]" in text
