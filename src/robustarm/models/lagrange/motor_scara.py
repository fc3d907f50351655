"""A SCARA (RRPR) *with motors*, as a :class:`~robustarm.models.lagrange.dh_chain.DHChain`.

The seed's SCARA (§4.1–4.2, :func:`robustarm.models.lagrange.robots.scara_dh_chain`) has no
motors. This one exists for what that one cannot show: every joint driven through a gear (a
ball screw on the quill), so rotor i rides on link i − 1 and couples to the joints before it
(e.g. b13 = k_r3 I_m3, the screw's rotor turning with link 2). The symbolic derivation
(:func:`robustarm.models.lagrange.symbolic.robots.scara`, ``robustarm derive scara``) is built on
the same
table and parameter names. Its numbers are a mid-size industrial SCARA's, not the seed's.

DH frames at the far end of each link, as the seed does for eq. 2.70, so a link's centre of
mass sits at (l_i − a_i, 0, 0) in its own frame.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from robustarm.models.lagrange.dh_chain import (
    DHChain,
    DHJoint,
    Link,
    Matrix3,
    Rotor,
    diagonal_inertia,
)
from robustarm.models.lagrange.robots import rod_along_x


@dataclass(frozen=True)
class MotorScaraParams:
    """A SCARA arm with motors, RRPR, in SI units; defaults: a mid-size SCARA (0.8 m reach).

    DH table (standard, every z axis vertical, up): joint 1 (a1, 0, d1, q1), joint 2
    (a2, 0, 0, q2), joint 3 prismatic (0, 0, q3, 0), joint 4 (0, 0, −d4, q4); q3 > 0 raises the
    quill, and gravity g acts along −z0 (the convention of :mod:`robustarm.models.scara_geometry`).

    a1, a2 : upper arm and forearm lengths [m]; d1 : height of the arm above the base [m];
    d4 : quill length, from frame 3 (its top) down to frame 4 (the flange) [m]; l1, l2 :
    distance of links 1, 2's centres of mass from their joint axes [m]; l3 : the quill's
    centre of mass below frame 3 [m]; l4 : the tool's centre of mass below frame 4 [m];
    m_l1 … m_l4 : link masses [kg]; I_l1 … I_l4 : link moments about the vertical axis through
    their centres of mass [kg·m²]; k_r1 … k_r4 : gear ratios (k_r3 of the ball screw, in
    rad/m); m_m1 … m_m4, I_m1 … I_m4 : rotor masses [kg] and axial moments [kg·m²]; g [m/s²].
    """

    a1: float = 0.45
    a2: float = 0.35
    d1: float = 0.40
    d4: float = 0.30
    l1: float = 0.225
    l2: float = 0.175
    l3: float = 0.15
    l4: float = 0.03
    m_l1: float = 15.0
    m_l2: float = 10.0
    m_l3: float = 2.0
    m_l4: float = 1.0
    I_l1: float = 15.0 * 0.45**2 / 12
    I_l2: float = 10.0 * 0.35**2 / 12
    I_l3: float = 2.0 * 0.015**2 / 2
    I_l4: float = 1.0 * 0.04**2 / 2
    k_r1: float = 50.0
    k_r2: float = 50.0
    k_r3: float = 2 * math.pi / 0.02
    k_r4: float = 20.0
    m_m1: float = 2.0
    m_m2: float = 1.5
    m_m3: float = 1.0
    m_m4: float = 0.5
    I_m1: float = 3e-4
    I_m2: float = 2e-4
    I_m3: float = 1e-4
    I_m4: float = 5e-5
    g: float = 9.81

    def __post_init__(self) -> None:
        name = type(self).__name__
        for f in dataclasses.fields(self):
            value = float(getattr(self, f.name))
            if not np.isfinite(value):
                raise ValueError(f"{name}.{f.name} = {value!r}: expected a finite number")
            if f.name != "g" and value < 0:
                raise ValueError(f"{name}.{f.name} = {value!r}: expected a non-negative value")
            object.__setattr__(self, f.name, value)

    @classmethod
    def from_lengths_and_masses(
        cls,
        link_lengths: tuple[float, float] = (0.45, 0.35),
        link_masses: tuple[float, float, float, float] = (15.0, 10.0, 2.0, 1.0),
    ) -> MotorScaraParams:
        """Links 1, 2 as uniform rods of lengths a1, a2 (centre of mass at mid-length,
        I = m a²/12); the quill a 30 mm × 0.3 m rod, the tool an 80 mm disc; the default
        motors."""
        (a1, a2), (m1, m2, m3, m4) = link_lengths, link_masses
        return cls(
            a1=a1, a2=a2, l1=a1 / 2, l2=a2 / 2,
            m_l1=m1, m_l2=m2, m_l3=m3, m_l4=m4,
            I_l1=m1 * a1**2 / 12, I_l2=m2 * a2**2 / 12,
            I_l3=m3 * 0.015**2 / 2, I_l4=m4 * 0.04**2 / 2,
        )  # fmt: skip


def motor_scara_inertias(p: MotorScaraParams) -> tuple[Matrix3, Matrix3, Matrix3, Matrix3]:
    """The links' inertia tensors about their centres of mass, in their DH frames.

    Only the vertical moments enter a SCARA's dynamics (every ω is vertical); the other moments
    are those of the shapes assumed: rods along x (links 1, 2), a cylinder of length d4 (the
    quill: I_t = I_z/2 + m d4²/12) and a thin disc (the tool).
    """
    quill_t = p.I_l3 / 2 + p.m_l3 * p.d4**2 / 12
    return (
        rod_along_x(p.I_l1),
        rod_along_x(p.I_l2),
        diagonal_inertia(quill_t, quill_t, p.I_l3),
        diagonal_inertia(p.I_l4 / 2, p.I_l4 / 2, p.I_l4),
    )


def motor_scara_dh_chain(p: MotorScaraParams) -> DHChain:
    """The SCARA of :class:`MotorScaraParams` as a serial chain (rotor i on link i − 1)."""
    I1, I2, I3, I4 = motor_scara_inertias(p)
    return DHChain(
        joints=(
            DHJoint("revolute", a=p.a1, d=p.d1),
            DHJoint("revolute", a=p.a2),
            DHJoint("prismatic"),
            DHJoint("revolute", d=-p.d4),
        ),
        links=(
            Link(p.m_l1, (p.l1 - p.a1, 0.0, 0.0), I1),
            Link(p.m_l2, (p.l2 - p.a2, 0.0, 0.0), I2),
            Link(p.m_l3, (0.0, 0.0, -p.l3), I3),
            Link(p.m_l4, (0.0, 0.0, -p.l4), I4),
        ),
        rotors=tuple(
            Rotor(getattr(p, f"m_m{i}"), getattr(p, f"I_m{i}"), getattr(p, f"k_r{i}"))
            for i in (1, 2, 3, 4)
        ),
        gravity_vector=(0.0, 0.0, -p.g),
    )
