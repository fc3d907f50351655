"""Rigid bodies and frame placements, independent of any dynamics library.

A :class:`RigidBody` is the inertial part of eq. 2.24: its mass, the position of its centre of
mass and its inertia tensor about the centre of mass, all expressed in the frame it is fixed to
(a joint frame, or a payload's frame). The solid-shape constructors give the bodies Simscape
builds from geometry and density.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.types import Array

Vector3 = tuple[float, float, float]
Matrix3 = tuple[Vector3, Vector3, Vector3]

_ZERO3: Vector3 = (0.0, 0.0, 0.0)
_ZERO33: Matrix3 = (_ZERO3, _ZERO3, _ZERO3)


def _vector3(name: str, value: object) -> Vector3:
    array = np.asarray(value, dtype=float)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} = {value!r}: expected 3 finite numbers")
    x, y, z = (float(v) for v in array)
    return (x, y, z)


def _matrix3(name: str, value: object) -> Matrix3:
    array = np.asarray(value, dtype=float)
    if array.shape != (3, 3):
        raise ValueError(f"{name} = {value!r}: expected a 3 × 3 matrix")
    a, b, c = (_vector3(name, row) for row in array)
    return (a, b, c)


def check_inertia_tensor(name: str, inertia: Array, *, triangle: bool = False) -> None:
    """Raise unless ``inertia : (3, 3)`` is finite, symmetric and positive semidefinite, and
    with ``triangle`` its principal moments satisfy I_a + I_b >= I_c (every real body does).

    The triangle inequalities are asked of URDF links and of bodies that met them before a
    change, not of every tensor: the seed's planar parameters give only the inertia about z
    (diag(0, 0, I) stands for a body whose other moments do not matter in the plane).
    """
    if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
        raise ValueError(f"{name}: expected a finite 3 × 3 inertia tensor, got {inertia!r}")
    scale = max(float(np.abs(inertia).max()), 1e-300)
    if np.abs(inertia - inertia.T).max() > 1e-12 * scale:
        raise ValueError(f"{name}: inertia tensor {inertia.tolist()} is not symmetric")
    moments = np.linalg.eigvalsh(inertia)  # ascending
    if moments.min() < -1e-12 * scale:
        raise ValueError(f"{name}: inertia tensor {inertia.tolist()} is not positive semidefinite")
    if triangle and not satisfies_triangle(inertia):
        raise ValueError(
            f"{name}: principal moments {[float(f'{m:.6g}') for m in moments]} kg·m² break the "
            "triangle inequality I1 + I2 >= I3 that every rigid body meets"
        )


def satisfies_triangle(inertia: Array) -> bool:
    """Whether the principal moments of ``inertia : (3, 3)`` satisfy I1 + I2 >= I3 (to 1e-9)."""
    moments = np.linalg.eigvalsh(np.asarray(inertia, dtype=float))
    return bool(moments[0] + moments[1] >= moments[2] - 1e-9 * max(float(moments[2]), 1e-300))


@dataclass(frozen=True)
class RigidBody:
    """A rigid body fixed to a frame.

    mass [kg] ≥ 0; com : (3,) centre of mass in the frame [m]; inertia : (3, 3) inertia tensor
    about the centre of mass, in the frame's axes [kg·m²].
    """

    mass: float
    com: Vector3 = _ZERO3
    inertia: Matrix3 = _ZERO33

    def __post_init__(self) -> None:
        mass = float(self.mass)
        if not (np.isfinite(mass) and mass >= 0):
            raise ValueError(f"mass = {self.mass!r}: expected a finite non-negative value [kg]")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", _vector3("com", self.com))
        tensor = np.asarray(self.inertia, dtype=float)
        check_inertia_tensor("inertia", tensor)
        object.__setattr__(self, "inertia", _matrix3("inertia", tensor))

    def inertia_matrix(self) -> Array:
        """The inertia tensor about the centre of mass : (3, 3) [kg·m²]."""
        return np.array(self.inertia)


@dataclass(frozen=True)
class Placement:
    """A frame's pose in its parent frame: translation ``xyz`` [m] and URDF roll-pitch-yaw
    angles ``rpy`` [rad] (R = R_z(yaw) R_y(pitch) R_x(roll))."""

    xyz: Vector3 = _ZERO3
    rpy: Vector3 = _ZERO3

    def __post_init__(self) -> None:
        object.__setattr__(self, "xyz", _vector3("xyz", self.xyz))
        object.__setattr__(self, "rpy", _vector3("rpy", self.rpy))


def point_mass(mass: float, at: Vector3 = _ZERO3) -> RigidBody:
    """A point mass [kg] at ``at`` [m]: no inertia about its own centre."""
    return RigidBody(mass, at)


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}: expected a positive finite value")
    return value


def solid_box(size: Vector3, density: float, centre: Vector3 = _ZERO3) -> RigidBody:
    """A solid box of edge lengths ``size = (l_x, l_y, l_z)`` [m] aligned with the frame axes,
    centred at ``centre`` [m], of uniform ``density`` [kg/m³].

    m = ρ l_x l_y l_z;  I_xx = m (l_y² + l_z²)/12, and cyclically.
    """
    lx, ly, lz = (_positive("box edge", v) for v in size)
    mass = _positive("density", density) * lx * ly * lz
    inertia = np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2]) * mass / 12
    return RigidBody(mass, centre, _matrix3("inertia", inertia))


def solid_cylinder(
    radius: float, length: float, density: float, centre: Vector3 = _ZERO3
) -> RigidBody:
    """A solid cylinder of ``radius`` and ``length`` [m] with its axis along z, centred at
    ``centre`` [m], of uniform ``density`` [kg/m³].

    m = ρ π r² L;  I_zz = m r²/2;  I_xx = I_yy = m (3 r² + L²)/12.
    """
    r, length_ = _positive("radius", radius), _positive("length", length)
    mass = _positive("density", density) * np.pi * r**2 * length_
    across = mass * (3 * r**2 + length_**2) / 12
    inertia = np.diag([across, across, mass * r**2 / 2])
    return RigidBody(float(mass), centre, _matrix3("inertia", inertia))
