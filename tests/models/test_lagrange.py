"""The Lagrangian chain model (§2.1): against the closed-form two-link (eq. 2.69) and SCARA
(§4.1–4.2) and the Pinocchio two-link, payloads, an experiment with a Lagrangian plant, the
τ = Y π (eq. 2.68), and base parameters by rank."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.experiments import bundled_experiments
from robustarm.models import (
    Model,
    TwoLinkArm,
    TwoLinkParams,
    christoffel_coriolis,
    forward_dynamics,
    inverse_dynamics,
)
from robustarm.models.base_parameters import base_parameters
from robustarm.models.closed_form.scara import ScaraArm, params_from_geometry
from robustarm.models.friction import Friction
from robustarm.models.lagrange import LagrangianChain
from robustarm.models.lagrange.dh_chain import (
    DHChain,
    DHJoint,
    Link,
    Rotor,
    diagonal_inertia,
)
from robustarm.models.lagrange.motor_scara import MotorScaraParams
from robustarm.models.lagrange.regressor import inertia_first_order, parameter_names
from robustarm.models.registry import six_joint_chain
from robustarm.models.robots import load_robot
from robustarm.models.scara_geometry import REAL, WRONG
from robustarm.models.tree.two_link import two_link_tree
from robustarm.simulate import run_simulation

MOTORS = TwoLinkParams(k_r1=100, k_r2=100, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01)


def _states(rng: np.random.Generator, n: int, size: int = 40) -> tuple[np.ndarray, ...]:
    return (
        rng.uniform(-np.pi, np.pi, (size, n)),
        rng.normal(0, 2, (size, n)),
        rng.normal(0, 3, (size, n)),
    )


def assert_same_dynamics(a: Model, b: Model, rng: np.random.Generator, atol: float) -> None:
    """B, C, g, U and the inverse and forward dynamics agree on random states."""
    q, dq, ddq = _states(rng, a.n, size=100)
    np.testing.assert_allclose(a.mass_matrix(q), b.mass_matrix(q), rtol=0, atol=atol)
    np.testing.assert_allclose(a.coriolis(q, dq), b.coriolis(q, dq), rtol=0, atol=atol)
    np.testing.assert_allclose(a.gravity(q), b.gravity(q), rtol=0, atol=atol)
    np.testing.assert_allclose(a.potential_energy(q), b.potential_energy(q), rtol=0, atol=atol)
    np.testing.assert_allclose(
        inverse_dynamics(a, q, dq, ddq), inverse_dynamics(b, q, dq, ddq), rtol=0, atol=atol
    )
    # q̈ = B⁻¹ (τ − …) scales B's round-off by ‖B⁻¹‖: a relative tolerance.
    np.testing.assert_allclose(
        forward_dynamics(a, q, dq, ddq), forward_dynamics(b, q, dq, ddq), rtol=1e-9, atol=atol
    )


CHAINS = {
    "two_link": lambda rng: LagrangianChain.two_link(MOTORS),
    "scara": lambda rng: LagrangianChain.scara(),
    "motor_scara": lambda rng: LagrangianChain.motor_scara(),
    "six_joint": lambda rng: six_joint_chain(),
}


@pytest.mark.parametrize("params", [MOTORS, TwoLinkParams(), TwoLinkParams(a2=0.8, m_p=2.0)])
def test_two_link_equals_the_closed_form(params: TwoLinkParams, rng) -> None:
    assert_same_dynamics(LagrangianChain.two_link(params), TwoLinkArm(params), rng, atol=1e-10)


@pytest.mark.parametrize("geometry", [REAL, WRONG], ids=["real", "wrong"])
def test_scara_equals_the_closed_form(geometry, rng) -> None:
    """The seed's SCARA, from the closed form's own parameters: U too, constant included (the
    chain puts each centre of mass at the closed form's height)."""
    params = params_from_geometry(geometry)
    assert_same_dynamics(LagrangianChain.scara(params), ScaraArm(params), rng, atol=1e-10)


def test_scara_payload_and_off_axis_parameters_equal_the_closed_form(rng) -> None:
    params = dataclasses.replace(params_from_geometry(WRONG), l1=0.03, I2=1e-3, g=3.7, m_p=0.4)
    lagrange = LagrangianChain.scara(params)
    assert lagrange.payload == 0.4
    assert_same_dynamics(lagrange, ScaraArm(params), rng, atol=1e-10)
    assert_same_dynamics(lagrange.with_payload(1.5), ScaraArm(params).with_payload(1.5), rng, 1e-10)
    assert lagrange.joint_names == ScaraArm().joint_names
    assert lagrange.joint_units == ScaraArm().joint_units


@pytest.mark.parametrize("mass", [0.0, 1.5, 7.0])
def test_two_link_payload_equals_the_closed_form(mass: float, rng) -> None:
    lagrange = LagrangianChain.two_link(MOTORS).with_payload(mass)
    assert_same_dynamics(lagrange, TwoLinkArm(MOTORS).with_payload(mass), rng, atol=1e-10)
    # The payload is replaced, not added, as the closed form's m_p is.
    carrying = LagrangianChain.two_link(dataclasses.replace(MOTORS, m_p=2.0))
    assert carrying.with_payload(mass) == lagrange
    # ... and the regressor sees it, lumped into link 2.
    q, dq, ddq = _states(rng, 2)
    np.testing.assert_allclose(
        lagrange.regressor(q, dq, ddq) @ lagrange.parameter_vector(),
        inverse_dynamics(lagrange, q, dq, ddq),
        rtol=1e-11, atol=1e-9,
    )  # fmt: skip


@pytest.mark.parametrize(
    "params",
    [
        TwoLinkParams(),
        TwoLinkParams(a1=0.5, a2=0.7),
        TwoLinkParams(a2=0.8, m_p=7.0),
        TwoLinkParams(
            a1=0.3, a2=0.8, l1=0.1, l2=0.6, m_l1=2, m_l2=7, I_l1=0.1, I_l2=0.3, m_m2=2, g=3.7
        ),
    ],
    ids=["seed", "wrong", "payload", "odd"],
)
def test_two_link_equals_the_pinocchio_tree_with_motors_off(params: TwoLinkParams, rng) -> None:
    assert_same_dynamics(LagrangianChain.two_link(params), two_link_tree(params), rng, atol=1e-9)


def test_two_link_with_motors_differs_from_the_tree_by_the_gyroscopic_term(rng) -> None:
    """Pinocchio's armature omits k_r2 I_m2 in b12 (see models/two_link_tree.py)."""
    q = _states(rng, 2)[0]
    lagrange, tree = LagrangianChain.two_link(MOTORS), two_link_tree(MOTORS)
    coupling = MOTORS.k_r2 * MOTORS.I_m2
    expected = np.broadcast_to([[0.0, coupling], [coupling, 0.0]], (len(q), 2, 2))
    np.testing.assert_allclose(lagrange.mass_matrix(q) - tree.mass_matrix(q), expected, atol=1e-9)


def _run(experiment: str, plant_robot: str, t_final: float = 0.2):
    overrides = (
        f"plant.robot={plant_robot}",
        "model.robot=two_link",
        "plant.payload=1.5",
        "plant.friction.viscous=[2.0, 1.0]",
        f"simulation.t_final={t_final}",
    )
    exp = build(load_experiment(bundled_experiments()[experiment], overrides))
    # The reference loop on both sides, so that only the models differ (the all-closed-form
    # run would otherwise take the compiled loop, compiled on first use: minutes on a busy box).
    result = run_simulation(exp.plant, exp.controller, exp.trajectory, exp.options)
    return exp, result


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["seed_ct_uncertain", "seed_robust_payload"])
def test_experiment_with_a_lagrangian_plant_equals_the_closed_form_run(experiment: str) -> None:
    """The Lagrangian two-link as the plant (with the payload and friction the config gives),
    the closed form as the controller's model: the run equals the all-closed-form one."""
    exp, lagrange = _run(experiment, "two_link_lagrange")
    assert isinstance(exp.plant.model, LagrangianChain) and isinstance(exp.model, TwoLinkArm)
    assert exp.plant.model.payload == 1.5
    assert exp.plant.model.joint_friction == Friction(viscous=(2.0, 1.0))
    _, closed = _run(experiment, "two_link")
    assert not lagrange.diverged and lagrange.q.shape == closed.q.shape == (201, 2)
    np.testing.assert_allclose(lagrange.q, closed.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lagrange.dq, closed.dq, rtol=0, atol=1e-9)
    np.testing.assert_allclose(lagrange.tau, closed.tau, rtol=0, atol=1e-7)


def test_registered_lagrangian_robots_equal_their_closed_forms(rng) -> None:
    assert_same_dynamics(load_robot("two_link_lagrange"), load_robot("two_link"), rng, 1e-10)
    assert_same_dynamics(load_robot("scara_lagrange"), load_robot("scara"), rng, 1e-10)


def test_remembered_configuration_is_never_stale(rng) -> None:
    """The model keeps its last q's kinematics: what it returns must not alias them, and a new
    q (or a q changed in place) must be recomputed."""
    model, closed = LagrangianChain.two_link(MOTORS), TwoLinkArm(MOTORS)
    q = np.array([0.3, -0.2])
    model.mass_matrix(q)[:] = 0.0
    model.gravity(q)[:] = 0.0
    np.testing.assert_allclose(model.mass_matrix(q), closed.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(model.gravity(q), closed.gravity(q), atol=1e-12)
    q[1] = 1.1
    np.testing.assert_allclose(model.mass_matrix(q), closed.mass_matrix(q), atol=1e-12)
    batch = rng.uniform(-np.pi, np.pi, (5, 2))
    np.testing.assert_allclose(model.mass_matrix(batch), closed.mass_matrix(batch), atol=1e-12)
    np.testing.assert_allclose(
        model.mass_matrix(batch[0]), closed.mass_matrix(batch[0]), atol=1e-12
    )
    assert model == LagrangianChain.two_link(MOTORS)
    assert hash(model) == hash(LagrangianChain.two_link(MOTORS))


def test_rotor_puts_kr_im_off_the_diagonal() -> None:
    """eq. 2.69: b12 carries k_r2 I_m2, b22 carries k_r2² I_m2, b11 carries k_r1² I_m1 + I_m2."""
    bare = LagrangianChain.two_link(dataclasses.replace(MOTORS, I_m1=0.0, I_m2=0.0))
    B = LagrangianChain.two_link(MOTORS).mass_matrix(np.zeros(2)) - bare.mass_matrix(np.zeros(2))
    np.testing.assert_allclose(B, [[100**2 * 0.01 + 0.01, 100 * 0.01], [1.0, 100**2 * 0.01]])


@pytest.mark.parametrize("name", CHAINS)
def test_regressor_times_parameters_is_torque(name: str, rng) -> None:
    model = CHAINS[name](rng)
    q, dq, ddq = _states(rng, model.n)
    Y = model.regressor(q, dq, ddq)
    assert Y.shape == (40, model.n, 11 * model.n)
    tau = inverse_dynamics(model, q, dq, ddq)
    np.testing.assert_allclose(Y @ model.parameter_vector(), tau, rtol=1e-11, atol=1e-9)


def test_regressor_does_not_depend_on_masses_or_inertias(rng) -> None:
    q, dq, ddq = _states(rng, 4)
    light = MotorScaraParams.from_lengths_and_masses((0.45, 0.35), (1, 1, 1, 1))
    np.testing.assert_allclose(
        LagrangianChain.motor_scara(light).regressor(q, dq, ddq),
        LagrangianChain.motor_scara().regressor(q, dq, ddq),
        atol=1e-12,
    )


def test_analytic_christoffel_matches_finite_differences(rng) -> None:
    model = six_joint_chain(rng)
    q, dq, _ = _states(rng, 6)
    np.testing.assert_allclose(
        model.coriolis(q, dq), christoffel_coriolis(model.mass_matrix, q, dq), atol=1e-8
    )


def test_gravity_is_the_gradient_of_the_potential(rng) -> None:
    model = six_joint_chain(rng)
    q = rng.uniform(-np.pi, np.pi, (20, 6))
    h = 1e-6
    grad = np.stack(
        [(model.potential_energy(q + h * e) - model.potential_energy(q - h * e)) / (2 * h)
         for e in np.eye(6)],
        axis=-1,
    )  # fmt: skip
    np.testing.assert_allclose(grad, model.gravity(q), rtol=1e-7, atol=1e-6)


def test_batch_axes_broadcast(rng) -> None:
    model = six_joint_chain(rng)
    q, dq, ddq = (x.reshape(4, 10, 6) for x in _states(rng, 6))
    assert model.mass_matrix(q).shape == (4, 10, 6, 6)
    assert model.coriolis(q, dq).shape == (4, 10, 6, 6)
    assert model.gravity(q).shape == (4, 10, 6)
    assert model.potential_energy(q).shape == (4, 10)
    assert model.regressor(q, dq, ddq).shape == (4, 10, 6, 66)
    np.testing.assert_allclose(model.mass_matrix(q[2, 3]), model.mass_matrix(q)[2, 3], atol=1e-14)


def test_motor_scara_statics_and_motor_coupling() -> None:
    p = MotorScaraParams()
    model = LagrangianChain.motor_scara(p)
    # Gravity (−z) loads only the quill, with everything it carries: link 3, link 4, rotor 4.
    np.testing.assert_allclose(
        model.gravity(np.zeros(4)), [0, 0, (p.m_l3 + p.m_l4 + p.m_m4) * p.g, 0], atol=1e-12
    )
    B = model.mass_matrix(np.zeros(4))
    assert B[2, 2] == pytest.approx(p.m_l3 + p.m_l4 + p.m_m4 + p.k_r3**2 * p.I_m3)
    assert B[0, 2] == pytest.approx(p.k_r3 * p.I_m3)  # the ball-screw rotor turns with link 2
    assert B[2, 3] == 0
    assert model.joint_units == ("rad", "rad", "m", "rad")


def test_motor_scara_from_lengths_and_masses() -> None:
    params = MotorScaraParams.from_lengths_and_masses((0.5, 0.3), (10, 8, 2, 1))
    arm = LagrangianChain.motor_scara(params, joint_friction=Friction(viscous=(1, 1, 5, 0.1)))
    assert arm.chain.joints[0].a == 0.5 and arm.chain.links[1].mass == 8
    assert arm.friction(np.ones(4)).tolist() == [1, 1, 5, 0.1]


def test_seed_regressor_has_five_base_parameters(motors_on: TwoLinkArm, rng) -> None:
    """The issue's claim, measured: rank 5 of 8 with motors and gravity on.

    y13 = q̈1 and y14 = k_r1² q̈1 are parallel; y11 = a1 y12 − a1² y13; y15 = y11 + a2 y16 − a2² y17.
    Gravity is what separates y11 from y12 (4 without it), and k_r2 ≠ 1 what keeps y18.
    """
    assert base_parameters(motors_on.regressor, 2, rng=rng).rank == 5
    no_gravity = TwoLinkArm(dataclasses.replace(MOTORS, g=0.0))
    assert base_parameters(no_gravity.regressor, 2, rng=rng).rank == 4
    unit_gear = TwoLinkArm(dataclasses.replace(MOTORS, k_r2=1.0))
    assert base_parameters(unit_gear.regressor, 2, rng=rng).rank == 4


def test_chain_regressor_base_parameters(rng) -> None:
    """On the seed's 8 columns (m, mx, Izz, Im per joint) the chain's Y has the seed's rank 5;
    all 22 columns give 7: a general chain may have its centres of mass off the link axis, so
    my_1 and my_2 are identifiable too (the seed's π sets them to zero)."""
    model = LagrangianChain.two_link(MOTORS)
    names = parameter_names(2)
    seed_columns = [names.index(f"{p}_{i}") for i in (1, 2) for p in ("m", "mx", "Izz", "Im")]
    seed_like = base_parameters(lambda *s: model.regressor(*s)[..., seed_columns], 2, rng=rng)
    assert seed_like.rank == base_parameters(TwoLinkArm(MOTORS).regressor, 2, rng=rng).rank == 5
    full = base_parameters(model.regressor, 2, rng=rng, order=inertia_first_order(names))
    assert full.rank == 7
    assert [names[j] for j in full.independent] == [
        "mx_1", "my_1", "Izz_1", "mx_2", "my_2", "Izz_2", "Im_2",
    ]  # fmt: skip
    # τ = Y_b π_b with the base parameters alone.
    q, dq, ddq = _states(rng, 2)
    pi_b = full.base_vector(model.parameter_vector())
    np.testing.assert_allclose(
        full.reduce(model.regressor(q, dq, ddq)) @ pi_b, inverse_dynamics(model, q, dq, ddq),
        rtol=1e-9, atol=1e-7,
    )  # fmt: skip


@pytest.mark.slow
def test_six_joint_base_parameters_reproduce_torque(rng) -> None:
    model = six_joint_chain(rng)
    base = base_parameters(model.regressor, 6, rng=rng, samples=100)
    assert base.rank < 66
    q, dq, ddq = _states(rng, 6)
    np.testing.assert_allclose(
        base.reduce(model.regressor(q, dq, ddq)) @ base.base_vector(model.parameter_vector()),
        inverse_dynamics(model, q, dq, ddq),
        rtol=1e-8, atol=1e-7,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Link(1.0, inertia=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "symmetric"),
        (lambda: Link(1.0, inertia=diagonal_inertia(-1, 1, 1)), "semi-definite"),
        (lambda: Link(1.0, inertia=diagonal_inertia(0, 0, 1)), "triangle"),
        (lambda: Link(-1.0), "non-negative"),
        (lambda: Link(1.0, com=(0, float("nan"), 0)), "3 finite numbers"),
        (lambda: DHJoint("spherical"), "revolute"),
        (lambda: Rotor(inertia=-1e-3), "rotor inertia"),
        (lambda: DHChain((DHJoint(),), ()), "1 joints"),
        (lambda: DHChain((DHJoint(),), (Link(1.0),), (Rotor(), Rotor())), "expected 0 or 1"),
        (lambda: DHChain((), ()), "at least one joint"),
        (lambda: MotorScaraParams(a1=-0.1), "MotorScaraParams.a1"),
        (lambda: LagrangianChain.two_link(MOTORS, joint_friction=Friction((1, 2, 3))), "3 values"),
        (lambda: LagrangianChain.two_link(MOTORS).with_payload(-1.0), "payload"),
        (
            lambda: LagrangianChain(DHChain((DHJoint(),), (Link(1.0),)), joint_names=("a", "b")),
            "2 joint names",
        ),
    ],
)
def test_bad_descriptions_are_rejected(build, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        build()


def test_point_mass_lumping_keeps_first_and_second_moments() -> None:
    link = Link(2.0, (0.1, 0.0, 0.0), diagonal_inertia(0.01, 0.02, 0.02))
    lumped = link.with_point_mass(1.0, (0.4, 0.0, 0.0))
    assert lumped.mass == 3.0
    np.testing.assert_allclose(np.multiply(lumped.com, 3.0), [0.2 + 0.4, 0, 0])
    # Inertia about the frame origin is additive: I_C + m |r|² about z.
    izz_origin = lumped.inertia[2][2] + 3.0 * lumped.com[0] ** 2
    assert izz_origin == pytest.approx(0.02 + 2.0 * 0.1**2 + 1.0 * 0.4**2)


def test_forward_kinematics_of_the_lagrangian_two_link_matches_the_closed_form() -> None:
    from robustarm.models import LagrangianChain, TwoLinkArm, TwoLinkParams

    params = TwoLinkParams(a1=0.7, a2=0.4)
    q = np.array([[0.3, -1.2], [2.0, 0.5]])
    np.testing.assert_allclose(
        LagrangianChain.two_link(params).joint_positions(q),
        TwoLinkArm(params).joint_positions(q),
        atol=1e-12,
    )
