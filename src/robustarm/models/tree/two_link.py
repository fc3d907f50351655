"""The seed's two-link planar arm (§2.2) built as a Pinocchio tree, to cross-check the closed
form of :mod:`robustarm.models.closed_form.two_link`.

Links in the x–y plane, both joints revolute about z, gravity along −y (g_0 = [0, −g, 0]).
Joint 2 sits at (a1, 0, 0) in joint 1's frame; the tip frame ``"tip"`` at (a2, 0, 0) in joint 2's.
Link i: mass m_li with its centre at (l_i, 0, 0) and inertia diag(0, I_li, I_li) about it (a
thin rod along x; only I_zz = I_li enters the planar dynamics). The payload m_p of §3.3 is a
point mass at the tip, carried by joint 2.

Motors (§2.1.1): rotor 1 sits on the fixed base, so only its armature k_r1² I_m1 remains;
rotor 2 sits on link 1 at a1, so its mass m_m2 and its inertia I_m2 about z ride on joint 1 and
its armature k_r2² I_m2 goes on joint 2. Pinocchio's armature omits the gyroscopic coupling
k_r2 I_m2 that eq. 2.69 has in b12 (the rotor spins at q̇1 + k_r2 q̇2, not k_r2 q̇2 alone), so
with k_r2 I_m2 ≠ 0 the tree's b12 is smaller than the closed form's by exactly k_r2 I_m2. With
the seed's parameters (no motors) the two models agree.
"""

from __future__ import annotations

from robustarm.models.bodies import Placement, RigidBody, point_mass
from robustarm.models.closed_form.two_link import TwoLinkParams
from robustarm.models.friction import Friction
from robustarm.models.tree.build import from_chain
from robustarm.models.tree.chain import BodyChain, ChainJoint
from robustarm.models.tree.model import PinocchioModel


def _rod(mass: float, centre_x: float, inertia_z: float) -> RigidBody:
    return RigidBody(
        mass, (centre_x, 0.0, 0.0), ((0.0, 0.0, 0.0), (0.0, inertia_z, 0.0), (0.0, 0.0, inertia_z))
    )


def _rotor(mass: float, centre_x: float, inertia_z: float) -> RigidBody:
    # A disc about z: physically consistent, and only I_zz matters in the plane.
    half = inertia_z / 2
    return RigidBody(
        mass, (centre_x, 0.0, 0.0), ((half, 0.0, 0.0), (0.0, half, 0.0), (0.0, 0.0, inertia_z))
    )


def two_link_body_chain(params: TwoLinkParams) -> BodyChain:
    """The two-link arm as a :class:`BodyChain` (joints ``"joint1"``, ``"joint2"``)."""
    p = params
    joint1 = ChainJoint(
        "joint1",
        "revolute",
        bodies=(_rod(p.m_l1, p.l1, p.I_l1), _rotor(p.m_m2, p.a1, p.I_m2)),
        rotor_inertia=p.I_m1,
        gear_ratio=p.k_r1,
    )
    joint2 = ChainJoint(
        "joint2",
        "revolute",
        placement=Placement((p.a1, 0.0, 0.0)),
        bodies=(_rod(p.m_l2, p.l2, p.I_l2), point_mass(p.m_p, (p.a2, 0.0, 0.0))),
        rotor_inertia=p.I_m2,
        gear_ratio=p.k_r2,
    )
    return BodyChain((joint1, joint2), gravity=(0.0, -p.g, 0.0), tip=Placement((p.a2, 0.0, 0.0)))


def two_link_tree(
    params: TwoLinkParams | None = None, *, joint_friction: Friction | None = None
) -> PinocchioModel:
    """The two-link arm of ``params`` (default: the seed's) as a Pinocchio model."""
    return from_chain(two_link_body_chain(params or TwoLinkParams()), joint_friction=joint_friction)
