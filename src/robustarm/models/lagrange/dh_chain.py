"""The description of a serial chain for the Lagrange formulation of §2.1: Denavit–Hartenberg
joints, link inertias and joint motors (rotors), all in SI units.

Frames follow the standard DH convention: frame i is fixed to link i, at the far end of the
link, and joint i moves link i about (revolute) or along (prismatic) the axis z_{i−1} of frame
i−1. Frame 0 is the base frame, in which the gravity vector g_0 is given.

Rotor i (the motor of joint i) sits on link i−1 at the origin of frame i−1 and spins about
z_{i−1} at k_ri q̇_i (§2.1.1, eq. 2.26–2.27: p_mi = p_{i−1}, z_mi = z_{i−1}); rotor 1 sits on the
base.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from robustarm.types import Array

JointKind = Literal["revolute", "prismatic"]
Vector3 = tuple[float, float, float]
Matrix3 = tuple[Vector3, Vector3, Vector3]

# Relative tolerance of the symmetry / definiteness / triangle-inequality tests of an inertia
# tensor: the tensors come from CAD tables or hand algebra, so round-off of a few ulps is normal.
_INERTIA_RTOL = 1e-9


def _finite(name: str, value: float) -> float:
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{name} = {value!r}: expected a finite number")
    return value


def _non_negative(name: str, value: float) -> float:
    value = _finite(name, value)
    if value < 0:
        raise ValueError(f"{name} = {value!r}: expected a non-negative value")
    return value


def _vector3(name: str, value: object) -> Vector3:
    array = np.asarray(value, dtype=float)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} = {value!r}: expected 3 finite numbers")
    x, y, z = (float(v) for v in array)
    return (x, y, z)


def diagonal_inertia(ixx: float, iyy: float, izz: float) -> Matrix3:
    """The 3 × 3 inertia tensor diag(ixx, iyy, izz) [kg·m²] (principal axes = frame axes)."""
    return ((ixx, 0.0, 0.0), (0.0, iyy, 0.0), (0.0, 0.0, izz))


def _inertia_tensor(name: str, value: object) -> Matrix3:
    """Validate a physical inertia tensor: symmetric, positive semi-definite, and with principal
    moments that satisfy the triangle inequality (any real body does; a wrong sign on a product
    of inertia usually breaks it)."""
    array = np.asarray(value, dtype=float)
    if array.shape != (3, 3) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} = {value!r}: expected a 3 × 3 matrix of finite numbers")
    tol = _INERTIA_RTOL * max(1.0, float(np.abs(array).max()))
    if np.abs(array - array.T).max() > tol:
        raise ValueError(f"{name} = {value!r}: an inertia tensor must be symmetric")
    moments = np.linalg.eigvalsh(0.5 * (array + array.T))
    if moments[0] < -tol:
        raise ValueError(f"{name} = {value!r}: an inertia tensor must be positive semi-definite")
    if moments[0] + moments[1] < moments[2] - tol:
        raise ValueError(
            f"{name} = {value!r}: principal moments {moments.tolist()} break the triangle "
            "inequality I1 + I2 ≥ I3 (no real body has them; a planar link's moment I about z "
            "is e.g. diag(0, I, I) for a slender rod along x)"
        )
    a, b, c = (_vector3(name, row) for row in array)
    return (a, b, c)


@dataclass(frozen=True)
class DHJoint:
    """One row of the standard DH table: A_i = Rot_z(ϑ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i).

    kind : "revolute" (q_i = ϑ_i − theta [rad]) or "prismatic" (q_i = d_i − d [m]);
    a [m], alpha [rad], d [m], theta [rad] : the constant DH parameters; for the joint's own
    variable, ``theta`` (revolute) or ``d`` (prismatic) is the offset added to q_i.
    """

    kind: JointKind = "revolute"
    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("revolute", "prismatic"):
            raise ValueError(f"kind = {self.kind!r}: expected 'revolute' or 'prismatic'")
        for name in ("a", "alpha", "d", "theta"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))


@dataclass(frozen=True)
class Link:
    """The rigid link i: mass [kg], centre of mass (3,) [m] and inertia tensor (3, 3) about the
    centre of mass [kg·m²], both in the link's DH frame i (eq. 2.18, 2.24)."""

    mass: float
    com: Vector3 = (0.0, 0.0, 0.0)
    inertia: Matrix3 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _non_negative("link mass", self.mass))
        object.__setattr__(self, "com", _vector3("link com", self.com))
        object.__setattr__(self, "inertia", _inertia_tensor("link inertia", self.inertia))

    def with_point_mass(self, mass: float, position: Vector3) -> Link:
        """This link lumped with a point mass [kg] at ``position`` (3,) [m] in frame i, by the
        parallel-axis theorem (e.g. a payload held at the tip)."""
        mass = _non_negative("point mass", mass)
        total = self.mass + mass
        if total == 0:
            return self
        r1, r2 = np.asarray(self.com), np.asarray(_vector3("point position", position))
        com = (self.mass * r1 + mass * r2) / total

        def steiner(m: float, r: Array) -> Array:  # m Sᵀ(r) S(r), eq. 2.58
            return m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))

        inertia = np.asarray(self.inertia) + steiner(self.mass, r1 - com) + steiner(mass, r2 - com)
        return Link(total, _vector3("com", com), _inertia_tensor("inertia", inertia))


@dataclass(frozen=True)
class Rotor:
    """The rotor of a joint motor (§2.1.1, eq. 2.25–2.27).

    mass [kg]; inertia : moment about the spin axis I_m [kg·m²]; gear_ratio k_r [-] (rad/m for
    a prismatic joint; a negative value reverses the rotor); transverse_inertia : moment about
    any axis through its centre of mass perpendicular to the spin axis [kg·m²]. The rotor is
    axially symmetric (the seed's assumption, which makes its tensor invariant to its own
    spin). The seed uses I_m alone, so the transverse moment defaults to zero; it only matters
    when the rotor's axis itself turns about a perpendicular axis.
    """

    mass: float = 0.0
    inertia: float = 0.0
    gear_ratio: float = 0.0
    transverse_inertia: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", _non_negative("rotor mass", self.mass))
        object.__setattr__(self, "inertia", _non_negative("rotor inertia", self.inertia))
        object.__setattr__(self, "gear_ratio", _finite("rotor gear_ratio", self.gear_ratio))
        object.__setattr__(
            self,
            "transverse_inertia",
            _non_negative("rotor transverse_inertia", self.transverse_inertia),
        )


@dataclass(frozen=True)
class DHChain:
    """A serial manipulator: joints[i], links[i] and rotors[i] belong to joint / link i + 1.

    rotors : () for a chain without motors, else one :class:`Rotor` per joint;
    gravity_vector : g_0 (3,) [m/s²] in the base frame (eq. 2.36). The default, −9.81 along y,
    suits planar arms drawn in the x–y plane like the seed's; an arm standing on the floor with
    z up wants (0, 0, −9.81).
    """

    joints: tuple[DHJoint, ...]
    links: tuple[Link, ...]
    rotors: tuple[Rotor, ...] = ()
    gravity_vector: Vector3 = (0.0, -9.81, 0.0)
    revolute: tuple[bool, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "joints", tuple(self.joints))
        object.__setattr__(self, "links", tuple(self.links))
        object.__setattr__(self, "rotors", tuple(self.rotors))
        n = len(self.joints)
        if n == 0:
            raise ValueError("a serial chain needs at least one joint")
        if len(self.links) != n:
            raise ValueError(f"{len(self.links)} links for {n} joints: expected one link a joint")
        if not self.rotors:
            object.__setattr__(self, "rotors", tuple(Rotor() for _ in range(n)))
        elif len(self.rotors) != n:
            raise ValueError(f"{len(self.rotors)} rotors for {n} joints: expected 0 or {n}")
        expected: tuple[tuple[str, tuple[object, ...], type], ...] = (
            ("joints", self.joints, DHJoint),
            ("links", self.links, Link),
            ("rotors", self.rotors, Rotor),
        )
        for name, items, cls in expected:
            if not all(isinstance(item, cls) for item in items):
                raise ValueError(f"{name} must all be {cls.__name__} objects")
        object.__setattr__(self, "gravity_vector", _vector3("gravity_vector", self.gravity_vector))
        object.__setattr__(self, "revolute", tuple(j.kind == "revolute" for j in self.joints))

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)
