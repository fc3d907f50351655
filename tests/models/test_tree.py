"""Pinocchio-backed models: cross-checks against the closed-form two-link arm (§2.2), the
Panda against Pinocchio's ABA, URDF loading and its errors,
payloads, wrong copies, Data isolation and the registry of built-in robots."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from robustarm.models import (
    Friction,
    Model,
    TwoLinkArm,
    TwoLinkParams,
    forward_dynamics,
    inverse_dynamics,
)
from robustarm.models.bodies import Placement, RigidBody, point_mass, solid_box
from robustarm.models.conformance import check_model
from robustarm.models.robots import builtin_robots, load_robot
from robustarm.models.tree.build import from_chain, from_urdf
from robustarm.models.tree.chain import BodyChain, ChainJoint
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.models.tree.model import PinocchioModel, with_payload
from robustarm.models.tree.two_link import two_link_tree
from robustarm.models.tree.wrong_copy import ParameterChange, wrong_copy

# Parameter sets without motors, where the tree and the closed form must agree exactly.
TWO_LINK_CASES = {
    "seed": TwoLinkParams(),
    "wrong": TwoLinkParams(a1=0.5, a2=0.7),
    "payload": TwoLinkParams(a2=0.8, m_p=7.0),
    "odd": TwoLinkParams(
        a1=0.3, a2=0.8, l1=0.1, l2=0.6, m_l1=2, m_l2=7, I_l1=0.1, I_l2=0.3, m_m2=2.0, g=3.7
    ),
}


def _states(rng: np.random.Generator, n: int, size: int = 40) -> tuple[np.ndarray, ...]:
    return (
        rng.uniform(-np.pi, np.pi, (size, n)),
        rng.normal(0, 2, (size, n)),
        rng.normal(0, 3, (size, n)),
    )


def assert_same_dynamics(a: Model, b: Model, rng: np.random.Generator, atol: float) -> None:
    """B, C, g, U and forward dynamics agree on random states."""
    q, dq, tau = _states(rng, a.n)
    np.testing.assert_allclose(b.mass_matrix(q), a.mass_matrix(q), rtol=0, atol=atol)
    np.testing.assert_allclose(b.coriolis(q, dq), a.coriolis(q, dq), rtol=0, atol=atol)
    np.testing.assert_allclose(b.gravity(q), a.gravity(q), rtol=0, atol=atol)
    np.testing.assert_allclose(b.potential_energy(q), a.potential_energy(q), rtol=0, atol=atol)
    np.testing.assert_allclose(
        forward_dynamics(b, q, dq, tau), forward_dynamics(a, q, dq, tau), rtol=0, atol=atol
    )


@pytest.mark.parametrize("name", TWO_LINK_CASES)
def test_two_link_tree_equals_closed_form(name: str, rng: np.random.Generator) -> None:
    params = TWO_LINK_CASES[name]
    assert_same_dynamics(TwoLinkArm(params), two_link_tree(params), rng, atol=1e-9)


def test_armature_omits_only_the_rotor_coupling(motors_on: TwoLinkArm, rng) -> None:
    """Pinocchio's armature k_r² I_m keeps eq. 2.69's diagonal rotor terms but not the
    gyroscopic k_r2 I_m2 in b12 (documented in two_link_tree); C, g are unaffected."""
    tree = two_link_tree(motors_on.params)
    q, dq, _ = _states(rng, 2)
    p = motors_on.params
    coupling = np.array([[0.0, p.k_r2 * p.I_m2], [p.k_r2 * p.I_m2, 0.0]])
    difference = motors_on.mass_matrix(q) - tree.mass_matrix(q)
    np.testing.assert_allclose(difference, np.broadcast_to(coupling, (40, 2, 2)), atol=1e-9)
    np.testing.assert_allclose(tree.coriolis(q, dq), motors_on.coriolis(q, dq), atol=1e-9)
    np.testing.assert_allclose(tree.gravity(q), motors_on.gravity(q), atol=1e-9)


def test_panda_forward_dynamics_equals_pinocchio_aba(rng) -> None:
    panda = load_robot("panda")
    assert isinstance(panda, PinocchioModel)
    assert panda.n == 7 and "panda_finger_joint1" not in panda.joint_names
    tree = panda.pinocchio_model()
    data = tree.createData()
    q, dq, tau = _states(rng, 7, size=5)
    expected = np.array([pin.aba(tree, data, *x) for x in zip(q, dq, tau, strict=True)])
    np.testing.assert_allclose(forward_dynamics(panda, q, dq, tau), expected, atol=1e-9)


# -- URDF -------------------------------------------------------------------------------------


def two_link_urdf(p: TwoLinkParams) -> str:
    """The seed's arm written as a URDF document (no motors)."""

    def link(name: str, mass: float, com: float, inertia: float) -> str:
        return (
            f'<link name="{name}"><inertial><origin xyz="{com} 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="0" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/>'
            "</inertial></link>"
        )

    def joint(name: str, parent: str, child: str, x: float) -> str:
        return (
            f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>'
            '<limit lower="-10" upper="10" effort="1e4" velocity="100"/></joint>'
        )

    return (
        '<robot name="two_link"><link name="base"/>'
        + joint("joint1", "base", "link1", 0.0)
        + link("link1", p.m_l1, p.l1, p.I_l1)
        + joint("joint2", "link1", "link2", p.a1)
        + link("link2", p.m_l2, p.l2, p.I_l2)
        + '<joint name="tip_joint" type="fixed"><parent link="link2"/><child link="tip"/>'
        + f'<origin xyz="{p.a2} 0 0"/></joint><link name="tip"/></robot>'
    )


def test_urdf_string_and_file_give_the_closed_form(tmp_path: Path, rng) -> None:
    params = TwoLinkParams(a1=0.3, a2=0.8, l1=0.1, l2=0.6, m_l1=2, m_l2=7, I_l1=0.1, I_l2=0.3)
    text = two_link_urdf(params)
    path = tmp_path / "two_link.urdf"
    path.write_text(text)
    gravity = (0.0, -params.g, 0.0)
    for source in (text, path, str(path)):
        model = from_urdf(source, gravity=gravity, tip_frame="tip")
        assert model.joint_names == ("joint1", "joint2")
        assert_same_dynamics(TwoLinkArm(params), model, rng, atol=1e-9)


def test_missing_urdf_names_the_file(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere" / "robot.urdf"
    with pytest.raises(RobotDescriptionError, match=re.escape(str(missing))) as info:
        from_urdf(missing)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("text", ["<robot name='x'><link name='a'></robot", "<notrobot/>", ""])
def test_malformed_urdf_names_the_file(tmp_path: Path, text: str) -> None:
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(RobotDescriptionError, match=re.escape(str(path))):
        from_urdf(path)


def test_malformed_urdf_string_says_so() -> None:
    with pytest.raises(RobotDescriptionError, match="<URDF string>"):
        from_urdf("<robot name='x'><link name='a'></robot")


def test_unsupported_joints_are_refused_naming_the_file(tmp_path: Path) -> None:
    path = tmp_path / "continuous.urdf"
    path.write_text(two_link_urdf(TwoLinkParams()).replace('"revolute"', '"continuous"', 1))
    with pytest.raises(RobotDescriptionError, match=f"{re.escape(str(path))}.*joint1.*continuous"):
        from_urdf(path)
    with pytest.raises(RobotDescriptionError, match="no joints named"):
        from_urdf(two_link_urdf(TwoLinkParams()), locked_joints=("elbow",))


# -- programmatic chains ----------------------------------------------------------------------


def test_chain_with_unaligned_and_prismatic_joints(rng) -> None:
    """A general chain passes the conformance checks, and a motor adds k_r² I_m to b_ii."""
    body = solid_box((0.3, 0.05, 0.04), 2700.0, (0.15, 0.0, 0.0))

    def chain(rotor: float) -> BodyChain:
        joints = (
            ChainJoint("j1", "revolute", (0.0, 0.0, 1.0), bodies=(body,)),
            ChainJoint(
                "j2",
                "revolute",
                (0.0, 1.0, 1.0),
                Placement((0.3, 0, 0), (0.1, 0, 0)),
                (body,),
                rotor_inertia=rotor,
                gear_ratio=50.0,
            ),
            ChainJoint("j3", "prismatic", (1.0, 0.0, 0.2), Placement((0.3, 0, 0)), (body,)),
        )
        return BodyChain(joints, tip=Placement((0.3, 0.0, 0.0)))

    plain, geared = from_chain(chain(0.0)), from_chain(chain(1e-4))
    assert plain.joint_units == ("rad", "rad", "m")
    report = check_model(plain, rng=rng, energy_duration=0.3)
    assert report.failures() == [], report
    q = rng.uniform(-1, 1, (10, 3))
    np.testing.assert_allclose(
        geared.mass_matrix(q) - plain.mass_matrix(q),
        np.broadcast_to(np.diag([0, 50.0**2 * 1e-4, 0]), (10, 3, 3)),
        atol=1e-12,
    )


def test_batches_and_broadcasting(rng) -> None:
    arm = two_link_tree()
    q = rng.uniform(-3, 3, (3, 4, 2))
    dq = rng.normal(size=(4, 2))
    assert arm.mass_matrix(q).shape == (3, 4, 2, 2)
    assert arm.coriolis(q, dq).shape == (3, 4, 2, 2)
    assert arm.gravity(q[0, 0]).shape == (2,)
    assert arm.potential_energy(q).shape == (3, 4)
    assert arm.joint_positions(q).shape == (3, 4, 2, 3)
    assert arm.tip_position(q).shape == (3, 4, 3)
    np.testing.assert_array_equal(arm.coriolis(q, dq)[2, 1], arm.coriolis(q[2, 1], dq[1]))
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        arm.mass_matrix(np.zeros(3))


def test_forward_kinematics_of_the_two_link(rng) -> None:
    p = TwoLinkParams(a1=0.7, a2=0.4)
    arm = two_link_tree(p)
    q = rng.uniform(-3, 3, (6, 2))
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    c12, s12 = np.cos(q.sum(-1)), np.sin(q.sum(-1))
    elbow = np.stack([p.a1 * c1, p.a1 * s1, 0 * c1], -1)
    tip = elbow + np.stack([p.a2 * c12, p.a2 * s12, 0 * c1], -1)
    np.testing.assert_allclose(arm.joint_positions(q)[:, 1], elbow, atol=1e-12)
    np.testing.assert_allclose(arm.joint_positions(q)[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(arm.tip_position(q), tip, atol=1e-12)


def test_friction_is_the_models(rng) -> None:
    friction = Friction(viscous=(2.0, 1.0), coulomb=(0.5, 0.3))
    arm = two_link_tree(joint_friction=friction)
    q, dq, ddq = _states(rng, 2)
    np.testing.assert_allclose(arm.friction(dq), friction(dq))
    tau = inverse_dynamics(arm, q, dq, ddq)
    np.testing.assert_allclose(forward_dynamics(arm, q, dq, tau), ddq, atol=1e-10)
    with pytest.raises(ValueError, match="expected 0 or 2"):
        two_link_tree(joint_friction=Friction(viscous=(1.0,)))


# -- payloads ---------------------------------------------------------------------------------


def test_point_payload_at_the_tip_is_the_parallel_axis_theorem(rng) -> None:
    p = TwoLinkParams(a1=0.9, a2=0.8, l2=0.3, m_l2=12.0, I_l2=1.5)
    m = 4.0
    loaded = with_payload(two_link_tree(p), "tip", point_mass(m))
    # Link 2 and the payload as one body: new mass, centre and inertia about that centre.
    mass = p.m_l2 + m
    centre = (p.m_l2 * p.l2 + m * p.a2) / mass
    inertia = p.I_l2 + p.m_l2 * (p.l2 - centre) ** 2 + m * (p.a2 - centre) ** 2
    lumped = TwoLinkArm(TwoLinkParams(a1=0.9, a2=0.8, l2=centre, m_l2=mass, I_l2=inertia))
    assert_same_dynamics(lumped, loaded, rng, atol=1e-9)
    # ... and the closed form's own tip payload m_p (§3.3).
    assert_same_dynamics(TwoLinkArm(dataclasses.replace(p, m_p=m)), loaded, rng, atol=1e-9)


def test_rigid_payload_adds_its_own_inertia(rng) -> None:
    p = TwoLinkParams()
    inertia = ((0.1, 0.0, 0.0), (0.0, 0.2, 0.0), (0.0, 0.0, 0.3))
    loaded = with_payload(
        two_link_tree(p), "tip", RigidBody(4.0, (0.1, 0, 0), inertia), placement=Placement()
    )
    # Centre at a2 + 0.1 from joint 2; I_zz = 0.3 about it.
    expected = with_payload(two_link_tree(p), "tip", point_mass(4.0, (0.1, 0.0, 0.0)))
    q = rng.uniform(-3, 3, (10, 2))
    np.testing.assert_allclose(
        loaded.mass_matrix(q) - expected.mass_matrix(q), np.full((10, 2, 2), 0.3), atol=1e-12
    )
    with pytest.raises(RobotDescriptionError, match="elbow"):
        with_payload(two_link_tree(p), "elbow", point_mass(1.0))


# -- wrong copies and state isolation ---------------------------------------------------------


def _snapshot(model: Model, q: np.ndarray, dq: np.ndarray) -> list[np.ndarray]:
    return [model.mass_matrix(q), model.coriolis(q, dq), model.gravity(q)]


def test_wrong_copy_leaves_the_original_untouched(rng) -> None:
    arm = two_link_tree()
    q, dq, _ = _states(rng, 2)
    before = _snapshot(arm, q, dq)
    changes = [
        ParameterChange("joint2", "joint_xyz", "replace", (0.5, 0.0, 0.0)),
        ParameterChange("joint2", "mass", "scale", 2.0),
        ParameterChange("joint2", "inertia", "scale", 2.0),
        ParameterChange("joint1", "com", "offset", (0.1, 0.0, 0.0)),
        ParameterChange("joint1", "armature", "replace", 0.5),
        ParameterChange("tip", "frame_xyz", "scale", 0.7),
    ]
    wrong = wrong_copy(arm, changes)
    for old, new in zip(before, _snapshot(arm, q, dq), strict=True):
        np.testing.assert_array_equal(old, new)
    np.testing.assert_allclose(arm.tip_position(np.zeros(2)), [2.0, 0.0, 0.0])
    np.testing.assert_allclose(wrong.tip_position(np.zeros(2)), [1.2, 0.0, 0.0])
    # The same wrong arm in closed form (the armature sits on b11 only).
    closed = TwoLinkArm(TwoLinkParams(a1=0.5, l1=0.6, m_l2=100.0, I_l2=20.0, k_r1=1.0, I_m1=0.5))
    assert_same_dynamics(closed, wrong, rng, atol=1e-9)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (ParameterChange("elbow", "mass", "scale", 2.0), "elbow"),
        (ParameterChange("joint1", "mass", "offset", -100.0), "negative"),
        (
            ParameterChange("joint1", "inertia", "replace", ((1, 2, 0), (0, 1, 0), (0, 0, 1))),
            "symm",
        ),
        (ParameterChange("joint1", "inertia", "scale", -1.0), "semidefinite"),
        (ParameterChange("nowhere", "frame_xyz", "offset", 1.0), "nowhere"),
    ],
)
def test_wrong_copy_refuses_impossible_changes(change: ParameterChange, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        wrong_copy(two_link_tree(), [change])


def test_parameter_change_checks_its_value() -> None:
    with pytest.raises(ValueError, match="broadcast"):
        ParameterChange("joint1", "com", "replace", (1.0, 2.0))
    with pytest.raises(ValueError, match="quantity"):
        ParameterChange("joint1", "length", "replace", 1.0)  # type: ignore[arg-type]


def test_two_models_never_share_data(rng) -> None:
    tree = two_link_tree().pinocchio_model()
    a, b = PinocchioModel(tree), PinocchioModel(tree)
    q1, q2 = rng.uniform(-3, 3, (2, 2))
    B1 = a.mass_matrix(q1)
    alone = b.mass_matrix(q2)
    # Interleaved calls on two models, and repeated calls on one, leave earlier results intact.
    a.mass_matrix(q2), b.mass_matrix(q1), a.coriolis(q2, q1), b.gravity(q1)
    np.testing.assert_array_equal(B1, two_link_tree().mass_matrix(q1))
    np.testing.assert_array_equal(b.mass_matrix(q2), alone)
    assert not np.shares_memory(a.mass_matrix(q1), a.mass_matrix(q1))
    # Changing the pinocchio.Model given, or the copy handed out, does not reach the adapter.
    tree.inertias[2] = pin.Inertia(1.0, np.zeros(3), np.eye(3))
    a.pinocchio_model().inertias[2] = pin.Inertia(1.0, np.zeros(3), np.eye(3))
    np.testing.assert_array_equal(a.mass_matrix(q1), B1)


# -- the registry -----------------------------------------------------------------------------


def test_builtin_robots_load_with_their_joint_counts() -> None:
    robots = builtin_robots()
    assert set(robots) == {
        "two_link",
        "two_link_pinocchio",
        "two_link_lagrange",
        "scara",
        "scara_wrong",
        "scara_pinocchio",
        "scara_pinocchio_wrong",
        "scara_lagrange",
        "panda",
        "ur5",
    }
    assert robots["panda"].joints == 7 and robots["ur5"].joints == 6
    assert robots["scara_pinocchio"].source == "Pinocchio tree, §4.1"
    assert robots["scara_lagrange"].source == "Lagrangian chain, §2.1"
    for name, info in robots.items():
        model = load_robot(name)
        assert isinstance(model, Model)
        assert model.n == info.joints, name
    with pytest.raises(ValueError, match="unknown robot 'puma'"):
        load_robot("puma")


@pytest.mark.parametrize("name", ["panda", "ur5", "scara_pinocchio", "two_link_pinocchio"])
def test_tree_regressor_times_parameters_is_the_inverse_dynamics(name: str, rng) -> None:
    """τ = Y π (eq. 2.68) with Pinocchio's regressor and the armature columns, payload and
    armature included; friction stays apart, as in the closed forms."""
    base = load_robot(name).with_payload(0.7)
    armature = [ParameterChange(j, "armature", "replace", 0.05) for j in base.joint_names]
    model = wrong_copy(base, armature)
    assert np.all(np.asarray(model.tree.armature) == 0.05)
    q, dq, ddq = (rng.uniform(-1.0, 1.0, (4, model.n)) for _ in range(3))
    Y, pi = model.regressor(q, dq, ddq), model.parameter_vector()
    assert Y.shape == (4, model.n, model.n_parameters) == (4, model.n, pi.size)
    tau = model.inverse_dynamics(q, dq, ddq) - model.friction(dq)
    np.testing.assert_allclose(Y @ pi, tau, rtol=1e-10, atol=1e-10 * np.abs(tau).max())
