"""The closed-form two-link planar arm of §2.2 (eq. 2.69–2.71).

Joint angles ϑ1, ϑ2 [rad] in the vertical plane; gravity acts along −y (g_0 = [0, −g, 0]).
Motors sit on the joint axes: rotor 1 on the base, rotor 2 on link 1 at distance a1 (§2.2).

The arithmetic lives in plain functions of a packed parameter array ``theta : (..., 16)``
(order :data:`PARAMETER_NAMES`) so that a batch of different arms is one array and the same
kernels serve the compiled loop too (:mod:`robustarm.fast`); :class:`TwoLinkArm` wraps them.
The dynamics (B, C, g) are written once, as ``*_into`` kernels that fill an output array and
run under NumPy (component-first arrays broadcast over batch axes) and under numba (one arm).
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from robustarm.kernels import kernel
from robustarm.models.closed_form.assemble import (
    PackedKernelMethods,
    call_matrix_kernel,
    call_vector_kernel,
)
from robustarm.models.closed_form.assemble import square as _square
from robustarm.models.closed_form.assemble import unpack as _unpack
from robustarm.models.closed_form.assemble import vector as _vector
from robustarm.models.friction import Friction
from robustarm.types import Array

PARAMETER_NAMES = (
    "a1", "a2", "l1", "l2", "m_l1", "m_l2", "I_l1", "I_l2",
    "k_r1", "k_r2", "m_m1", "m_m2", "I_m1", "I_m2", "g", "m_p",
)  # fmt: skip


@dataclass(frozen=True)
class TwoLinkParams:
    """Every parameter of eq. 2.69, in SI units. Defaults: the seed's arm (§3.1, §3.2.2).

    a1, a2 : link lengths [m]; l1, l2 : distance of each link's centre of mass from its joint
    axis [m]; m_l1, m_l2 : link masses [kg]; I_l1, I_l2 : link inertias about their centres of
    mass [kg·m²]; k_r1, k_r2 : gear ratios [-]; m_m1, m_m2 : rotor masses [kg]; I_m1, I_m2 :
    rotor inertias about their axes [kg·m²]; g : gravity [m/s²]; m_p : payload, a point mass at
    the tip of link 2 [kg] (§3.3).
    """

    a1: float = 1.0
    a2: float = 1.0
    l1: float = 0.5
    l2: float = 0.5
    m_l1: float = 50.0
    m_l2: float = 50.0
    I_l1: float = 10.0
    I_l2: float = 10.0
    k_r1: float = 0.0
    k_r2: float = 0.0
    m_m1: float = 0.0
    m_m2: float = 0.0
    I_m1: float = 0.0
    I_m2: float = 0.0
    g: float = 9.81
    m_p: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = float(getattr(self, f.name))
            if not np.isfinite(value):
                raise ValueError(f"{f.name} = {value!r}: expected a finite number")
            if f.name not in ("g",) and value < 0:
                raise ValueError(f"{f.name} = {value!r}: expected a non-negative value")
            object.__setattr__(self, f.name, value)

    def as_array(self) -> Array:
        """The packed parameter vector theta : (16,) in :data:`PARAMETER_NAMES` order."""
        return np.array([getattr(self, name) for name in PARAMETER_NAMES])


PARAMETER_VECTOR_NAMES = (
    "m_1", "m_1·l_C1", "I_1", "I_m1", "m_2", "m_2·l_C2", "I_2", "I_m2",
)  # fmt: skip
"""The names of π's entries (eq. 2.70): augmented link masses, first moments, inertias, rotors."""

DYNAMIC_FIELDS = ("l1", "l2", "m_l1", "m_l2", "I_l1", "I_l2", "m_m2", "I_m1", "I_m2")
"""The parameters π depends on; the rest (a_i, k_ri, g, m_p; m_m1 acts on nothing) fix Y."""


@kernel
def mass_matrix_into(p: Any, q: Array, out: Array) -> None:
    """B(q) of eq. 2.69 (b11, b12 = b21, b22), plus the tip payload m_p, into ``out[i, j]``.

    p : the packed parameters component-first (``p[i]`` is parameter i); q : the joint angles
    component-first. The payload is a point mass at the end of link 2 (distance a2 from joint
    2); it adds m_p J_pᵀ J_p with J_p the tip's position Jacobian. Shared by the NumPy wrapper
    :func:`mass_matrix` and the compiled loop (see :mod:`robustarm.kernels`).
    """
    a1, a2, l1, l2, m1, m2, I1, I2 = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    kr1, kr2, mm2, Im1, Im2, mp = p[8], p[9], p[11], p[12], p[13], p[15]
    c2 = np.cos(q[1])
    b11 = I1 + m1 * l1**2 + kr1**2 * Im1 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    b11 = b11 + Im2 + mm2 * a1**2 + mp * (a1**2 + a2**2 + 2 * a1 * a2 * c2)
    b12 = I2 + m2 * (l2**2 + a1 * l2 * c2) + kr2 * Im2 + mp * (a2**2 + a1 * a2 * c2)
    b22 = I2 + m2 * l2**2 + kr2**2 * Im2 + mp * a2**2
    out[0, 0] = b11
    out[0, 1] = b12
    out[1, 0] = b12
    out[1, 1] = b22


@kernel
def coriolis_into(p: Any, q: Array, dq: Array, out: Array) -> None:
    """C(q, q̇) from the seed's Christoffel symbols, h = −(m_l2 l2 + m_p a2) a1 s2, into ``out``."""
    a1, a2, l2, m2, mp = p[0], p[1], p[3], p[5], p[15]
    h = -(m2 * l2 + mp * a2) * a1 * np.sin(q[1])
    dq1, dq2 = dq[0], dq[1]
    out[0, 0] = h * dq2
    out[0, 1] = h * (dq1 + dq2)
    out[1, 0] = -h * dq1
    out[1, 1] = 0.0


@kernel
def gravity_into(p: Any, q: Array, out: Array) -> None:
    """g(q) of §2.2, plus the tip payload, into ``out[i]``."""
    a1, a2, l1, l2, m1, m2, mm2, g, mp = p[0], p[1], p[2], p[3], p[4], p[5], p[11], p[14], p[15]
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    g2 = (m2 * l2 + mp * a2) * g * c12
    out[0] = (m1 * l1 + mm2 * a1 + m2 * a1 + mp * a1) * g * c1 + g2
    out[1] = g2


def mass_matrix(theta: Array, q: Array) -> Array:
    """B(q) : (..., 2, 2) of eq. 2.69 (see :func:`mass_matrix_into`)."""
    return call_matrix_kernel(mass_matrix_into, 2, theta, q)


def coriolis(theta: Array, q: Array, dq: Array) -> Array:
    """C(q, q̇) : (..., 2, 2) (see :func:`coriolis_into`)."""
    return call_matrix_kernel(coriolis_into, 2, theta, q, dq)


def gravity(theta: Array, q: Array) -> Array:
    """g(q) : (..., 2) (see :func:`gravity_into`)."""
    return call_vector_kernel(gravity_into, 2, theta, q)


def potential_energy(theta: Array, q: Array) -> Array:
    """U(q) : (...), heights along +y from the base; g(q) = ∂U/∂q."""
    a1, a2, l1, l2, m1, m2, _I1, _I2, _kr1, _kr2, _mm1, mm2, _Im1, _Im2, g, mp = _unpack(theta)
    s1, s12 = np.sin(q[..., 0]), np.sin(q[..., 0] + q[..., 1])
    return g * (m1 * l1 * s1 + (mm2 + m2 + mp) * a1 * s1 + (m2 * l2 + mp * a2) * s12)


def parameter_vector(theta: Array) -> Array:
    """π : (..., 8) of eq. 2.70 (first moments and inertias about the DH frames at the tips).

    The payload sits at the origin of frame 2, so it adds to π5 (the mass of the augmented
    link 2) only.
    """
    a1, a2, l1, l2, m1, m2, I1, I2, _kr1, _kr2, _mm1, mm2, Im1, Im2, _g, mp = _unpack(theta)
    return _vector(
        [
            m1 + mm2,
            m1 * (l1 - a1),
            I1 + m1 * (l1 - a1) ** 2 + Im2,
            Im1,
            m2 + mp,
            m2 * (l2 - a2),
            I2 + m2 * (l2 - a2) ** 2,
            Im2,
        ]
    )


def joint_positions(theta: Array, q: Array) -> Array:
    """Forward kinematics: base, elbow and tip positions in the arm's plane : (..., 3, 3) [m].

    Rows are points (joint 1 at the origin, joint 2, the tip), columns x, y, z (z = 0).
    """
    a1, a2 = _unpack(theta)[:2]
    q1, q12 = q[..., 0], q[..., 0] + q[..., 1]
    elbow = [a1 * np.cos(q1), a1 * np.sin(q1)]
    tip = [elbow[0] + a2 * np.cos(q12), elbow[1] + a2 * np.sin(q12)]
    return _square([[0.0, 0.0, 0.0], [elbow[0], elbow[1], 0.0], [tip[0], tip[1], 0.0]])


def regressor(theta: Array, q: Array, dq: Array, ddq: Array) -> Array:
    """Y(q, q̇, q̈) : (..., 2, 8) of eq. 2.71, so that τ = Y π (eq. 2.68).

    Y depends on the geometry (a1, a2), the gear ratios and g, not on the dynamic parameters.
    """
    a1, a2, *_rest = _unpack(theta)
    kr1, kr2, g = _rest[6], _rest[7], _rest[12]  # the rest starts at l1
    c1, c2 = np.cos(q[..., 0]), np.cos(q[..., 1])
    s2, c12 = np.sin(q[..., 1]), np.cos(q[..., 0] + q[..., 1])
    dq1, dq2 = dq[..., 0], dq[..., 1]
    dd1, dd2 = ddq[..., 0], ddq[..., 1]
    y1: list[Array | float] = [
        a1**2 * dd1 + a1 * g * c1,
        2 * a1 * dd1 + g * c1,
        dd1,
        kr1**2 * dd1,
        (a1**2 + 2 * a1 * a2 * c2 + a2**2) * dd1
        + (a1 * a2 * c2 + a2**2) * dd2
        - 2 * a1 * a2 * s2 * dq1 * dq2
        - a1 * a2 * s2 * dq2**2
        + a1 * g * c1
        + a2 * g * c12,
        (2 * a1 * c2 + 2 * a2) * dd1
        + (a1 * c2 + 2 * a2) * dd2
        - 2 * a1 * s2 * dq1 * dq2
        - a1 * s2 * dq2**2
        + g * c12,
        dd1 + dd2,
        kr2 * dd2,
    ]
    y2: list[Array | float] = [
        0.0,
        0.0,
        0.0,
        0.0,
        (a1 * a2 * c2 + a2**2) * dd1 + a2**2 * dd2 + a1 * a2 * s2 * dq1**2 + a2 * g * c12,
        (a1 * c2 + 2 * a2) * dd1 + 2 * a2 * dd2 + a1 * s2 * dq1**2 + g * c12,
        dd1 + dd2,
        kr2 * dd1 + kr2**2 * dd2,
    ]
    shape = np.broadcast_shapes(*(np.shape(x) for x in y1 + y2))
    out = np.empty((*shape, 2, 8))
    out[..., 0, :] = _vector(y1)
    out[..., 1, :] = _vector(y2)
    return out


@dataclass(frozen=True)
class TwoLinkArm(PackedKernelMethods):
    """The two-link arm as a :class:`~robustarm.models.base.Model`.

    ``theta`` is ``(16,)`` for one arm or ``(B, 16)`` for a batch of arms;
    ``q`` then broadcasts against the batch axis.
    """

    params: TwoLinkParams = field(default_factory=TwoLinkParams)
    joint_friction: Friction = field(default_factory=Friction)
    theta: Array = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.joint_friction.check_size(2)
        object.__setattr__(self, "theta", self.params.as_array())

    n = 2
    joint_names = ("joint 1", "joint 2")
    joint_units = ("rad", "rad")
    _kernels: ClassVar[Any] = sys.modules[__name__]  # this module's kernels

    def regressor(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Y : (..., 2, 8) of eq. 2.71."""
        return regressor(self.theta, *(np.asarray(x, dtype=float) for x in (q, dq, ddq)))

    def parameter_vector(self) -> Array:
        """π : (8,) of eq. 2.70."""
        return parameter_vector(self.theta)

    def with_payload(self, mass: float) -> TwoLinkArm:
        """The same arm carrying a point mass [kg] at the tip of link 2."""
        return self.replace(m_p=mass)

    def replace(self, **changes: float) -> TwoLinkArm:
        """A copy with some parameters changed, e.g. the controller's wrong model."""
        return TwoLinkArm(dataclasses.replace(self.params, **changes), self.joint_friction)
