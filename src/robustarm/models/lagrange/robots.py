"""The seed's robots as :class:`~robustarm.models.lagrange.dh_chain.DHChain`\\ s, built
from the
closed forms' own parameter sets: the two-link planar arm (§2.2, :class:`TwoLinkParams`) and
the SCARA of §4.1–4.2 (:class:`~robustarm.models.closed_form.scara.ScaraParams`), so the
Lagrangian chain can be checked against each closed form parameter for parameter.

Both put DH frame n at the tip, where each closed form puts its payload m_p. (A SCARA with
motors, which the seed does not give, is :mod:`robustarm.models.lagrange.motor_scara`.)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Set

from robustarm.models.closed_form.scara import ScaraParams
from robustarm.models.closed_form.two_link import TwoLinkParams
from robustarm.models.lagrange.dh_chain import (
    DHChain,
    DHJoint,
    Link,
    Matrix3,
    Rotor,
    diagonal_inertia,
)

# The fields each builder models; any other field must be zero (a new field with a meaning
# the builder does not know should fail loudly, not be dropped).
_TWO_LINK_FIELDS = frozenset(
    ("a1", "a2", "l1", "l2", "m_l1", "m_l2", "I_l1", "I_l2",
     "k_r1", "k_r2", "m_m1", "m_m2", "I_m1", "I_m2", "g", "m_p")
)  # fmt: skip
_SCARA_FIELDS = frozenset(
    ("a1", "a2", "l1", "l2", "m1", "m2", "m3", "m4", "I1", "I2", "I3", "I4",
     "z1", "z2", "z3", "z4", "g", "m_p", "z_p")
)  # fmt: skip


def _check_modelled(params: object, modelled: Set[str], builder: str) -> None:
    for f in dataclasses.fields(params):  # type: ignore[arg-type]
        if f.name not in modelled and getattr(params, f.name) != 0:
            raise ValueError(f"{type(params).__name__}.{f.name} is not modelled by {builder}")


def rod_along_x(izz: float) -> Matrix3:
    """A slender rod along the link's x axis: diag(0, I, I). A planar arm only feels I_zz; this
    is the physical tensor that goes with it (the triangle inequality holds)."""
    return diagonal_inertia(0.0, izz, izz)


def thin_disc(izz: float) -> Matrix3:
    """A thin disc about z: diag(I/2, I/2, I), the physical tensor for a body of which only the
    moment about its (vertical) axis is known."""
    return diagonal_inertia(izz / 2, izz / 2, izz)


def two_link_dh_chain(params: TwoLinkParams) -> DHChain:
    """The seed's two-link arm (eq. 2.69): revolute joints about z, gravity along −y, frame i at
    the tip of link i, rotor 2 on link 1 at distance a1, the payload m_p at the tip of link 2."""
    _check_modelled(params, _TWO_LINK_FIELDS, "two_link_dh_chain")
    p = params
    link2 = Link(p.m_l2, (p.l2 - p.a2, 0.0, 0.0), rod_along_x(p.I_l2))
    return DHChain(
        joints=(DHJoint("revolute", a=p.a1), DHJoint("revolute", a=p.a2)),
        links=(
            Link(p.m_l1, (p.l1 - p.a1, 0.0, 0.0), rod_along_x(p.I_l1)),
            link2.with_point_mass(p.m_p, (0.0, 0.0, 0.0)),
        ),
        rotors=(Rotor(p.m_m1, p.I_m1, p.k_r1), Rotor(p.m_m2, p.I_m2, p.k_r2)),
        gravity_vector=(0.0, -p.g, 0.0),
    )


def scara_dh_chain(params: ScaraParams) -> DHChain:
    """The seed's SCARA (RRPR, no motors) of the closed form's parameters, e.g.
    ``params_from_geometry(REAL)`` or ``(WRONG)``.

    Every axis is vertical and gravity acts along −z, so only horizontal positions and vertical
    moments enter B and C, and heights enter U alone. The DH table keeps frames 1 and 2 at
    height 0 and places each centre of mass at its height z_i at q = 0 instead; frame 3 rises
    with d3 = q3, and frame 4 sits z_p above frame 3, at the tip, where the payload m_p rides.
    U is then the closed form's g Σ m_i (z_i + …), constant included. The closed form knows only
    the vertical moments I_i: links 1, 2 get rod tensors, the quill and the flange disc ones
    (any physical choice gives the same dynamics).
    """
    _check_modelled(params, _SCARA_FIELDS, "scara_dh_chain")
    p = params
    tip = Link(p.m4, (0.0, 0.0, p.z4 - p.z_p), thin_disc(p.I4))
    return DHChain(
        joints=(
            DHJoint("revolute", a=p.a1),
            DHJoint("revolute", a=p.a2),
            DHJoint("prismatic"),
            DHJoint("revolute", d=p.z_p),
        ),
        links=(
            Link(p.m1, (p.l1 - p.a1, 0.0, p.z1), rod_along_x(p.I1)),
            Link(p.m2, (p.l2 - p.a2, 0.0, p.z2), rod_along_x(p.I2)),
            Link(p.m3, (0.0, 0.0, p.z3), thin_disc(p.I3)),
            tip.with_point_mass(p.m_p, (0.0, 0.0, 0.0)),
        ),
        gravity_vector=(0.0, 0.0, -p.g),
    )
