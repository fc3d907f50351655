"""The closed-form SCARA (RRPR) dynamics: the textbook equations, from eq. 2.34, 2.38, 2.51.

Joints ϑ1, ϑ2 [rad] about z, d3 [m] along +z, ϑ4 [rad] about z; gravity along −z. Links 3
(quill) and 4 (flange) have their centres of mass on the axis of joints 3–4, at horizontal
distance a2 from joint 2. With M = m3 + m4 and c2 = cos ϑ2::

    b11 = I1 + m1 l1² + I2 + m2 (a1² + l2² + 2 a1 l2 c2) + M (a1² + a2² + 2 a1 a2 c2) + I3 + I4
    b12 = I2 + m2 (l2² + a1 l2 c2) + M (a2² + a1 a2 c2) + I3 + I4
    b22 = I2 + m2 l2² + M a2² + I3 + I4
    b14 = b24 = b44 = I4,   b33 = M,   b13 = b23 = b34 = 0

Only b11 and b12 depend on q (through ϑ2), so the Christoffel symbols (eq. 2.51) leave the
two-link pattern with h = −(m2 l2 + M a2) a1 sin ϑ2:
c11 = h ϑ̇2, c12 = h (ϑ̇1 + ϑ̇2), c21 = −h ϑ̇1, all other c_ij = 0.
Gravity acts on the prismatic joint only: g3 = M g; U = g (m1 z1 + m2 z2 + m3 (z3 + d3) +
m4 (z4 + d3)), where z_i is the height of link i's centre of mass at q = 0.

As in :mod:`robustarm.models.closed_form.two_link`, the kernels are functions of a packed parameter
array
``theta : (..., 19)`` (order :data:`PARAMETER_NAMES`) and broadcast over batch axes; B, C
and g are ``*_into`` kernels the compiled loop runs too (:mod:`robustarm.kernels`). Motors are
not modelled (the seed gives none for the SCARA).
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
from robustarm.models.closed_form.assemble import unpack as _unpack
from robustarm.models.friction import Friction
from robustarm.models.scara_geometry import JOINT_NAMES, JOINT_UNITS, REAL, ScaraGeometry
from robustarm.types import Array

PARAMETER_NAMES = (
    "a1", "a2", "l1", "l2", "m1", "m2", "m3", "m4",
    "I1", "I2", "I3", "I4", "z1", "z2", "z3", "z4", "g", "m_p", "z_p",
)  # fmt: skip


@dataclass(frozen=True)
class ScaraParams:
    """Every parameter of the closed form, SI units; :func:`params_from_geometry` gives the
    real and wrong trees of §4.2.

    a1, a2 : horizontal axis-to-axis lengths [m]; l1, l2 : distance of link 1's and link 2's
    centre of mass from their joint axis [m]; m1..m4 : link masses [kg]; I1..I4 : link inertias
    about the vertical axis through their centre of mass [kg·m²]; z1..z4 : heights of the
    centres of mass at q = 0 [m] (they only enter U); g : gravity [m/s²]; m_p : a payload, a
    point mass on the axis of joint 4 at the tip [kg], at height z_p when q = 0 [m].
    """

    a1: float
    a2: float
    l1: float
    l2: float
    m1: float
    m2: float
    m3: float
    m4: float
    I1: float
    I2: float
    I3: float
    I4: float
    z1: float
    z2: float
    z3: float
    z4: float
    g: float = 9.81
    m_p: float = 0.0
    z_p: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = float(getattr(self, f.name))
            if not np.isfinite(value):
                raise ValueError(f"{f.name} = {value!r}: expected a finite number")
            if not f.name.startswith(("z", "g")) and value < 0:
                raise ValueError(f"{f.name} = {value!r}: expected a non-negative value")
            object.__setattr__(self, f.name, value)

    def as_array(self) -> Array:
        """The packed parameter vector theta : (19,) in :data:`PARAMETER_NAMES` order."""
        return np.array([getattr(self, name) for name in PARAMETER_NAMES])


def params_from_geometry(geometry: ScaraGeometry = REAL, *, g: float = 9.81) -> ScaraParams:
    """The closed-form parameters of the solids described in :mod:`robustarm.models.scara_geometry`.

    Written out from the shapes (bars a_i × w × h, cylinders r² π a_i, density ρ) rather than
    taken from the tree's bodies, so the two implementations share only the geometry.
    """
    G = geometry
    rho, w, h = G.density, G.arm_width, G.arm_height
    m1, m2 = rho * G.a1 * w * h, rho * G.a2 * w * h
    m3 = rho * np.pi * G.quill_radius**2 * G.a3
    m4 = rho * np.pi * G.flange_radius**2 * G.a4
    top = G.base_length + h  # height of link 2's lower face = joint 3's frame at q3 = 0
    return ScaraParams(
        a1=G.a1,
        a2=G.a2,
        l1=G.a1 / 2,
        l2=G.a2 / 2,
        m1=m1,
        m2=m2,
        m3=m3,
        m4=m4,
        I1=m1 * (G.a1**2 + w**2) / 12,
        I2=m2 * (G.a2**2 + w**2) / 12,
        I3=m3 * G.quill_radius**2 / 2,
        I4=m4 * G.flange_radius**2 / 2,
        z1=G.base_length + h / 2,
        z2=top + h / 2,
        z3=top - G.a3 / 2,
        z4=top - G.a3 - G.a4 / 2,
        g=g,
        z_p=top - G.a3 - G.a4,
    )


@kernel
def mass_matrix_into(p: Any, q: Array, out: Array) -> None:
    """B(q) (eq. 2.34, entries in the module docstring) into ``out[i, j]``.

    p, q : component-first (``p[i]`` is parameter i of :data:`PARAMETER_NAMES`); shared by
    :func:`mass_matrix` and the compiled loop (see :mod:`robustarm.kernels`).
    """
    a1, a2, l1, l2, m1, m2, m3, m4 = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    I1, I2, I3, I4 = p[8], p[9], p[10], p[11]
    M = m3 + m4 + p[17]  # the payload rides with the quill and the flange, on their axis
    c2 = np.cos(q[1])
    b22 = I2 + m2 * l2**2 + M * a2**2 + I3 + I4
    b12 = b22 + (m2 * l2 + M * a2) * a1 * c2
    b11 = I1 + m1 * l1**2 + b22 + (m2 + M) * a1**2 + 2 * (m2 * l2 + M * a2) * a1 * c2
    for i in range(4):
        for j in range(4):
            out[i, j] = 0.0
    out[0, 0] = b11
    out[0, 1] = b12
    out[1, 0] = b12
    out[1, 1] = b22
    out[2, 2] = M
    out[0, 3] = I4
    out[1, 3] = I4
    out[3, 0] = I4
    out[3, 1] = I4
    out[3, 3] = I4


@kernel
def coriolis_into(p: Any, q: Array, dq: Array, out: Array) -> None:
    """C(q, q̇), Christoffel form (eq. 2.51), h = −(m2 l2 + M a2) a1 s2, into ``out[i, j]``."""
    a1, a2, l2, m2, m3, m4, m_p = p[0], p[1], p[3], p[5], p[6], p[7], p[17]
    h = -(m2 * l2 + (m3 + m4 + m_p) * a2) * a1 * np.sin(q[1])
    dq1, dq2 = dq[0], dq[1]
    for i in range(4):
        for j in range(4):
            out[i, j] = 0.0
    out[0, 0] = h * dq2
    out[0, 1] = h * (dq1 + dq2)
    out[1, 0] = -h * dq1


@kernel
def gravity_into(p: Any, q: Array, out: Array) -> None:
    """g(q): only the prismatic joint carries weight, g3 = (m3 + m4 + m_p) g, into ``out[i]``."""
    m3, m4, g, m_p = p[6], p[7], p[16], p[17]
    out[0] = 0.0
    out[1] = 0.0
    out[2] = (m3 + m4 + m_p) * g
    out[3] = 0.0


def mass_matrix(theta: Array, q: Array) -> Array:
    """B(q) : (..., 4, 4) (see :func:`mass_matrix_into`)."""
    return call_matrix_kernel(mass_matrix_into, 4, theta, q)


def coriolis(theta: Array, q: Array, dq: Array) -> Array:
    """C(q, q̇) : (..., 4, 4) (see :func:`coriolis_into`)."""
    return call_matrix_kernel(coriolis_into, 4, theta, q, dq)


def gravity(theta: Array, q: Array) -> Array:
    """g(q) : (..., 4) (see :func:`gravity_into`)."""
    return call_vector_kernel(gravity_into, 4, theta, q)


def joint_positions(theta: Array, q: Array) -> Array:
    """Forward kinematics: the origins of joint frames 1–4 and the tip : (..., 5, 3) [m].

    The frames are those of :mod:`robustarm.models.scara_geometry` (the tree's): joint 1 on top of
    the
    base, joint 2 on top of link 1, joint 3 at the end of link 2 moved by d3, joint 4 at the
    quill's lower end, the tip at the flange's lower face. The heights follow from the centres
    of mass: arm height h = z2 − z1, base length z1 − h/2, quill length a3 = 2 (top − z3).
    """
    a1, a2, *rest = _unpack(theta)
    z1, z2, z3, z_p = rest[10], rest[11], rest[12], rest[-1]
    h = z2 - z1
    base, top = z1 - h / 2, z2 - h / 2  # joint 1's height; joints 2 and 3's at d3 = 0
    quill = 2 * (top - z3)
    q1, q12, d3 = q[..., 0], q[..., 0] + q[..., 1], q[..., 2]
    x1, y1 = a1 * np.cos(q1), a1 * np.sin(q1)
    x2, y2 = x1 + a2 * np.cos(q12), y1 + a2 * np.sin(q12)
    zero = 0 * q1
    rows = [
        (zero, zero, base + zero),
        (x1, y1, top + zero),
        (x2, y2, top + d3),
        (x2, y2, top + d3 - quill),
        (x2, y2, z_p + d3),
    ]
    out = np.empty((*np.shape(q1), len(rows), 3))
    for i, row in enumerate(rows):
        for k, value in enumerate(row):
            out[..., i, k] = value
    return out


def potential_energy(theta: Array, q: Array) -> Array:
    """U(q) : (...) [J] (eq. 2.38), heights along +z from the world origin."""
    *_, m1, m2, m3, m4, _I1, _I2, _I3, _I4, z1, z2, z3, z4, g, m_p, z_p = _unpack(theta)
    d3 = q[..., 2]
    return g * (m1 * z1 + m2 * z2 + m3 * (z3 + d3) + m4 * (z4 + d3) + m_p * (z_p + d3))


PARAMETER_VECTOR_NAMES = ("J_1", "m_2", "m_2·l_2", "J_2", "M", "I_3", "I_4")
"""π of :func:`parameter_vector`: J_1 = I1 + m1 l1², m2, m2 l2, J_2 = I2 + m2 l2², the mass
M = m3 + m4 + m_p carried by the quill, I3, I4."""

DYNAMIC_FIELDS = ("l1", "l2", "m1", "m2", "m3", "m4", "I1", "I2", "I3", "I4")
"""The parameters π depends on; a_i and g fix Y (the heights z_i only enter U's constant)."""


def parameter_vector(theta: Array) -> Array:
    """π : (..., 7), in which B, C and g above are linear (names :data:`PARAMETER_VECTOR_NAMES`)."""
    _a1, _a2, l1, l2, m1, m2, m3, m4, I1, I2, I3, I4, *_z, _g, m_p, _zp = _unpack(theta)
    return np.stack(
        np.broadcast_arrays(I1 + m1 * l1**2, m2, m2 * l2, I2 + m2 * l2**2, m3 + m4 + m_p, I3, I4),
        axis=-1,
    )


def regressor(theta: Array, q: Array, dq: Array, ddq: Array) -> Array:
    """Y(q, q̇, q̈) : (..., 4, 7) with Y π = B q̈ + C q̇ + g, from the entries in the module
    docstring: b22 = J_2 + M a2² + I3 + I4, b12 = b22 + (m2 l2 + M a2) a1 c2, b11 = J_1 + b22 +
    (m2 + M) a1² + 2 (m2 l2 + M a2) a1 c2, h = −(m2 l2 + M a2) a1 s2, g3 = M g."""
    a1, a2, g = _unpack(theta)[0], _unpack(theta)[1], _unpack(theta)[16]
    c2, s2 = np.cos(q[..., 1]), np.sin(q[..., 1])
    dq1, dq2 = dq[..., 0], dq[..., 1]
    dd1, dd2, dd3, dd4 = (ddq[..., i] for i in range(4))
    zero = 0.0 * dd1
    # Per unit of each parameter: b11 dd1 + b12 dd2 + ..., and the velocity terms of C q̇
    # (τ1: h (2 q̇1 q̇2 + q̇2²), τ2: −h q̇1²), h per unit of m2 l2 + M a2 being −a1 s2.
    v1 = -a1 * s2 * (2 * dq1 * dq2 + dq2**2)
    v2 = a1 * s2 * dq1**2
    x1 = 2 * a1 * c2 * dd1 + a1 * c2 * dd2 + v1  # per unit of m2 l2 (and of M a2, times a2)
    x2 = a1 * c2 * dd1 + v2
    rows = [
        [dd1, a1**2 * dd1, x1, dd1 + dd2, (a1**2 + a2**2) * dd1 + a2**2 * dd2 + a2 * x1,
         dd1 + dd2, dd1 + dd2 + dd4],
        [zero, zero, x2, dd1 + dd2, a2**2 * (dd1 + dd2) + a2 * x2, dd1 + dd2, dd1 + dd2 + dd4],
        [zero, zero, zero, zero, dd3 + g + zero, zero, zero],
        [zero, zero, zero, zero, zero, zero, dd1 + dd2 + dd4],
    ]  # fmt: skip
    return np.stack([np.stack(np.broadcast_arrays(*row), axis=-1) for row in rows], axis=-2)


@dataclass(frozen=True)
class ScaraArm(PackedKernelMethods):
    """The closed-form SCARA as a :class:`~robustarm.models.base.Model` (default: the real tree).

    ``theta`` is ``(19,)`` for one arm or ``(B, 19)`` for a batch; ``q`` broadcasts against it.
    A wrong model is ``ScaraArm(params_from_geometry(WRONG))`` or
    ``ScaraArm(dataclasses.replace(params, m2=0.2))``.
    """

    params: ScaraParams = field(default_factory=lambda: params_from_geometry(REAL))
    joint_friction: Friction = field(default_factory=Friction)
    theta: Array = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.joint_friction.check_size(4)
        object.__setattr__(self, "theta", self.params.as_array())

    n = 4
    joint_names = JOINT_NAMES
    joint_units = JOINT_UNITS
    _kernels: ClassVar[Any] = sys.modules[__name__]  # this module's kernels

    def regressor(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Y : (..., 4, 7) (see :func:`regressor`)."""
        return regressor(self.theta, *(np.asarray(x, dtype=float) for x in (q, dq, ddq)))

    def parameter_vector(self) -> Array:
        """π : (7,) (see :func:`parameter_vector`)."""
        return parameter_vector(self.theta)

    def with_payload(self, mass: float) -> ScaraArm:
        """The same arm carrying a point mass [kg] at the tip, on the axis of joint 4."""
        return dataclasses.replace(self, params=dataclasses.replace(self.params, m_p=mass))
