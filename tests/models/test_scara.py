"""The SCARA of §4.1–4.2: the closed form against the Pinocchio tree built from the same
geometry, and the documented geometry and masses."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robustarm.models import forward_dynamics
from robustarm.models.closed_form.scara import (
    ScaraArm,
    ScaraParams,
    coriolis,
    gravity,
    mass_matrix,
    params_from_geometry,
)
from robustarm.models.scara_geometry import REAL, WRONG, ScaraGeometry, base_body, link_bodies
from robustarm.models.tree.scara import scara_tree

GEOMETRIES = {"real": REAL, "wrong": WRONG}


def _states(rng: np.random.Generator, size: int = 40) -> tuple[np.ndarray, ...]:
    q = rng.uniform(-np.pi, np.pi, (size, 4))
    q[:, 2] = rng.uniform(-0.2, 0.2, size)  # the quill's stroke [m]
    return q, rng.normal(0, 2, (size, 4)), rng.normal(0, 0.5, (size, 4))


@pytest.mark.parametrize("name", GEOMETRIES)
def test_closed_form_equals_tree(name: str, rng: np.random.Generator) -> None:
    geometry = GEOMETRIES[name]
    closed, tree = ScaraArm(params_from_geometry(geometry)), scara_tree(geometry)
    q, dq, tau = _states(rng)
    np.testing.assert_allclose(tree.mass_matrix(q), closed.mass_matrix(q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(tree.coriolis(q, dq), closed.coriolis(q, dq), rtol=0, atol=1e-9)
    np.testing.assert_allclose(tree.gravity(q), closed.gravity(q), rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        tree.potential_energy(q), closed.potential_energy(q), rtol=0, atol=1e-9
    )
    # B's smallest eigenvalue is I4 ≈ 2.5e-6 kg·m², so accelerations reach ~1e5 rad/s²: compare
    # them relative to their size.
    ddq_tree, ddq_closed = forward_dynamics(tree, q, dq, tau), forward_dynamics(closed, q, dq, tau)
    np.testing.assert_allclose(ddq_tree, ddq_closed, rtol=1e-9, atol=1e-9)


def test_documented_masses() -> None:
    """The masses written in scara.py's docstring (ρ = 1000 kg/m³)."""
    np.testing.assert_allclose(
        [b.mass for b in link_bodies(REAL)], [0.08, 0.16, 0.0471239, 0.0125664], rtol=1e-5
    )
    np.testing.assert_allclose(
        [b.mass for b in link_bodies(WRONG)], [0.0704, 0.24, 0.0628319, 0.0251327], rtol=1e-5
    )
    bases = [base_body(REAL).mass, base_body(WRONG).mass]
    np.testing.assert_allclose(bases, [0.251327, 0.150796], rtol=1e-5)


def test_seed_dimensions() -> None:
    """§4.2: the two trees differ in the base length and the four link lengths only."""
    assert (REAL.base_radius, REAL.base_length) == (0.04, 0.05)
    assert (REAL.a1, REAL.a2, REAL.a3, REAL.a4) == (0.1, 0.2, 0.15, 0.01)
    assert (WRONG.base_radius, WRONG.base_length) == (0.04, 0.03)
    assert (WRONG.a1, WRONG.a2, WRONG.a3, WRONG.a4) == (0.088, 0.3, 0.2, 0.02)
    changed = {
        f.name for f in dataclasses.fields(REAL) if getattr(REAL, f.name) != getattr(WRONG, f.name)
    }
    assert changed == {"base_length", "a1", "a2", "a3", "a4"}


def test_structure_of_the_dynamics(rng) -> None:
    """Gravity loads the prismatic joint only; it is decoupled from the revolute joints."""
    arm = ScaraArm()
    q, _, _ = _states(rng)
    p = arm.params
    np.testing.assert_allclose(
        arm.gravity(q), np.broadcast_to([0, 0, (p.m3 + p.m4) * p.g, 0], (40, 4))
    )
    B = arm.mass_matrix(q)
    np.testing.assert_array_equal(B[:, 2, [0, 1, 3]], 0.0)
    np.testing.assert_allclose(B[:, 2, 2], p.m3 + p.m4)
    np.testing.assert_allclose(B[:, [0, 1, 3], 3], p.I4)
    assert arm.joint_units == ("rad", "rad", "m", "rad")


@pytest.mark.parametrize("name", GEOMETRIES)
def test_forward_kinematics_of_the_tree(name: str, rng) -> None:
    G = GEOMETRIES[name]
    tree = scara_tree(G)
    q, _, _ = _states(rng, size=8)
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    c12, s12 = np.cos(q[:, 0] + q[:, 1]), np.sin(q[:, 0] + q[:, 1])
    x, y = G.a1 * c1 + G.a2 * c12, G.a1 * s1 + G.a2 * s12
    z = G.base_length + G.arm_height + q[:, 2] - G.a3 - G.a4
    np.testing.assert_allclose(tree.tip_position(q), np.stack([x, y, z], -1), atol=1e-12)
    joints = tree.joint_positions(q)
    np.testing.assert_allclose(joints[:, 0], np.broadcast_to([0, 0, G.base_length], (8, 3)))
    np.testing.assert_allclose(joints[:, 1, :2], np.stack([G.a1 * c1, G.a1 * s1], -1))


def test_batch_of_arms_equals_single_arms(rng) -> None:
    arms = [ScaraArm(params_from_geometry(g)) for g in (REAL, WRONG, ScaraGeometry(a2=0.5))]
    theta = np.stack([arm.theta for arm in arms])
    q, dq, _ = _states(rng, size=3)
    B, C, g = mass_matrix(theta, q), coriolis(theta, q, dq), gravity(theta, q)
    for i, arm in enumerate(arms):
        np.testing.assert_array_equal(B[i], arm.mass_matrix(q[i]))
        np.testing.assert_array_equal(C[i], arm.coriolis(q[i], dq[i]))
        np.testing.assert_array_equal(g[i], arm.gravity(q[i]))
    assert ScaraArm().mass_matrix(q[0]).shape == (4, 4)
    assert ScaraArm().potential_energy(q).shape == (3,)


def test_bad_parameters_are_rejected() -> None:
    with pytest.raises(ValueError, match="a3"):
        ScaraGeometry(a3=0.0)
    with pytest.raises(ValueError, match="m2"):
        dataclasses.replace(params_from_geometry(REAL), m2=-1.0)
    assert isinstance(dataclasses.replace(params_from_geometry(REAL), z3=-1.0), ScaraParams)


def test_tip_payload_closed_form_equals_tree(rng) -> None:
    """A 0.3 kg point mass at the tip: the closed form's m_p against Pinocchio's appended body."""
    from robustarm.models.tree.scara import scara_tree

    closed, tree = ScaraArm().with_payload(0.3), scara_tree().with_payload(0.3)
    q = rng.uniform(-1, 1, (20, 4))
    dq = rng.normal(size=(20, 4))
    np.testing.assert_allclose(closed.mass_matrix(q), tree.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(closed.coriolis(q, dq), tree.coriolis(q, dq), atol=1e-12)
    np.testing.assert_allclose(closed.gravity(q), tree.gravity(q), atol=1e-12)
    assert closed.gravity(q)[0, 2] == pytest.approx(ScaraArm().gravity(q)[0, 2] + 0.3 * 9.81)
    np.testing.assert_allclose(
        closed.potential_energy(q) - ScaraArm().potential_energy(q),
        tree.potential_energy(q) - scara_tree().potential_energy(q),
        atol=1e-12,
    )


def test_closed_form_forward_kinematics_matches_the_tree(rng) -> None:
    from robustarm.models.tree.scara import scara_tree

    for geometry in (REAL, WRONG):
        closed, tree = ScaraArm(params_from_geometry(geometry)), scara_tree(geometry)
        q = rng.uniform(-1, 1, (6, 4))
        points = closed.joint_positions(q)
        assert points.shape == (6, 5, 3)
        np.testing.assert_allclose(points[:, :4], tree.joint_positions(q), atol=1e-12)
        np.testing.assert_allclose(points[:, 4], tree.tip_position(q), atol=1e-12)
