"""A rigid-body tree computed by Pinocchio, as a :class:`~robustarm.models.base.Model`.

Pinocchio keeps a tree's fixed parameters (``pinocchio.Model``) apart from its scratch buffers
(``pinocchio.Data``) and writes every result into the buffers. This adapter owns one private
copy of the tree and one Data of its own, so two adapters never share state, and it hands out
fresh arrays, never views of Data. One adapter is not safe to call from two threads at once.

Shapes: ``q, dq : (..., n)``. Pinocchio works on one configuration at a time, so a batch is a
Python loop over the leading axes (a later issue compiles it).

The quantities are those of eq. 2.48 (joint space, no contact forces):

* B(q) by the composite rigid-body algorithm (eq. 2.34), armature k_r² I_m on the diagonal;
* C(q, q̇) by Pinocchio's Coriolis matrix, the Christoffel form of eq. 2.50–2.51;
* g(q) = ∂U/∂q (eq. 2.45) and U(q) = −Σ m_i g_0ᵀ p_i (eq. 2.38) with g_0 = ``model.gravity``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from robustarm.models.bodies import Placement, RigidBody, point_mass
from robustarm.models.friction import Friction
from robustarm.models.tree.convert import se3, spatial_inertia
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.types import Array, Index


def _joint_unit(joint: Any) -> str:
    # Pinocchio's prismatic joints are JointModelP{X,Y,Z} and JointModelPrismaticUnaligned.
    return "m" if joint.shortname().startswith("JointModelP") else "rad"


def _check_tree(tree: Any) -> None:
    """Only trees whose every joint is one scalar coordinate (revolute or prismatic) fit the
    Model protocol's q : (n,); continuous joints (cos/sin pairs) and floating bases do not."""
    for j in range(1, tree.njoints):
        joint = tree.joints[j]
        if joint.nq != 1 or joint.nv != 1:
            raise RobotDescriptionError(
                f"joint {tree.names[j]!r} ({joint.shortname()}) has nq = {joint.nq}, "
                f"nv = {joint.nv}: only revolute and prismatic joints with limits are supported "
                "(a URDF 'continuous' joint or a floating base is not)"
            )
    if tree.nq == 0:
        raise RobotDescriptionError("the tree has no joints")


@dataclass(frozen=True, eq=False)
class PinocchioModel:
    """A Pinocchio tree as a Model.

    tree : the ``pinocchio.Model`` (copied; later changes to the argument do not reach this
    model); joint_friction : F_v, F_s of eq. 2.48; tip_frame : the frame :meth:`tip_position`
    reports (default: the tree's last frame). Treat ``tree`` as read-only; call
    :meth:`pinocchio_model` for a copy to change or to hand to Pinocchio.
    """

    tree: Any
    joint_friction: Friction = field(default_factory=Friction)
    tip_frame: str = ""
    _data: Any = field(init=False, repr=False)
    _lower: tuple[Index, Index] = field(init=False, repr=False)
    _frictionless: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        tree = pin.Model(self.tree)
        _check_tree(tree)
        self.joint_friction.check_size(tree.nv)
        tip = self.tip_frame or tree.frames[len(tree.frames) - 1].name
        if not tree.existFrame(tip):
            raise RobotDescriptionError(f"tip frame {tip!r} is not a frame of the tree")
        object.__setattr__(self, "tree", tree)
        object.__setattr__(self, "tip_frame", tip)
        object.__setattr__(self, "_data", tree.createData())
        # Index of B's strict lower triangle, cached: np.tril_indices costs ~10 µs a call.
        object.__setattr__(self, "_lower", np.tril_indices(tree.nv, -1))
        friction = self.joint_friction
        object.__setattr__(self, "_frictionless", not (friction.viscous or friction.coulomb))

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.tree.nv)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(str(name) for name in list(self.tree.names)[1:])

    @property
    def joint_units(self) -> tuple[str, ...]:
        """The unit of each joint coordinate: "rad" (revolute) or "m" (prismatic)."""
        return tuple(_joint_unit(self.tree.joints[j]) for j in range(1, self.tree.njoints))

    def pinocchio_model(self) -> Any:
        """A copy of the ``pinocchio.Model``, for calling Pinocchio directly."""
        return pin.Model(self.tree)

    # -- batching ---------------------------------------------------------------------------

    def _rows(self, *arrays: Array) -> tuple[tuple[int, ...], list[Array]]:
        """Broadcast the inputs against each other, check the last axis is n, flatten the rest."""
        given = [np.asarray(a, dtype=float) for a in arrays]
        # np.broadcast_arrays costs microseconds; skip it in the common equal-shape case.
        if any(a.shape != given[0].shape for a in given):
            given = list(np.broadcast_arrays(*given))
        shape = given[0].shape
        if len(shape) == 0 or shape[-1] != self.n:
            raise ValueError(f"expected arrays of shape (..., {self.n}), got {shape}")
        return shape[:-1], [np.ascontiguousarray(a.reshape(-1, self.n)) for a in given]

    def _map(self, kernel: Callable[..., Any], tail: tuple[int, ...], *arrays: Array) -> Array:
        """Run ``kernel`` on each row and stack the results into ``(..., *tail)``.

        Assigning into ``out`` copies each result, so nothing returned aliases Pinocchio's Data.
        """
        batch, rows = self._rows(*arrays)
        out = np.empty((rows[0].shape[0], *tail))
        for i in range(out.shape[0]):
            out[i] = kernel(*(r[i] for r in rows))
        return out.reshape((*batch, *tail))

    # -- the Model protocol -----------------------------------------------------------------

    def mass_matrix(self, q: Array) -> Array:
        """B(q) : (..., n, n), symmetric positive definite (eq. 2.34)."""

        def kernel(q_: Array) -> Any:
            return pin.crba(self.tree, self._data, q_)

        B = self._map(kernel, (self.n, self.n), q)
        # Pinocchio 3 fills only the upper triangle (4 fills both): mirror it, once per batch.
        rows, cols = self._lower
        B[..., rows, cols] = B[..., cols, rows]
        return B

    def coriolis(self, q: Array, dq: Array) -> Array:
        """C(q, q̇) : (..., n, n) in the Christoffel form (eq. 2.50–2.51)."""

        def kernel(q_: Array, dq_: Array) -> Any:
            return pin.computeCoriolisMatrix(self.tree, self._data, q_, dq_)

        return self._map(kernel, (self.n, self.n), q, dq)

    def gravity(self, q: Array) -> Array:
        """g(q) : (..., n) [N·m or N] (eq. 2.45)."""

        def kernel(q_: Array) -> Any:
            return pin.computeGeneralizedGravity(self.tree, self._data, q_)

        return self._map(kernel, (self.n,), q)

    def friction(self, dq: Array) -> Array:
        """F_v q̇ + F_s sgn(q̇) : (..., n) (eq. 2.48)."""
        return self.joint_friction(dq)

    # -- the regressor: τ = Y π, linear in the inertial parameters (eq. 2.68) -------------------

    @property
    def n_parameters(self) -> int:
        """p = 10 inertial parameters per body + one armature per joint."""
        return 10 * (self.tree.njoints - 1) + self.n

    def regressor(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Y(q, q̇, q̈) : (..., n, p) with Y π = B q̈ + C q̇ + g (eq. 2.68; friction apart, as in
        the closed forms' regressors).

        Pinocchio's joint-torque regressor (``computeJointTorqueRegressor``: per body m, m·c,
        and the rotational inertia about the joint frame's origin) followed by one column per
        joint for its armature, q̈_i (Pinocchio's regressor leaves the armature out).
        """

        def kernel(q_: Array, dq_: Array, ddq_: Array) -> Any:
            Y = pin.computeJointTorqueRegressor(self.tree, self._data, q_, dq_, ddq_)
            return np.hstack([Y, np.diag(ddq_)])

        return self._map(kernel, (self.n, self.n_parameters), q, dq, ddq)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """One name per column of :meth:`regressor`, e.g. "panda_joint2.mx", "panda_joint2.Ia"."""
        body = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
        joints = self.joint_names
        return tuple(f"{j}.{b}" for j in joints for b in body) + tuple(f"{j}.Ia" for j in joints)

    def parameter_vector(self) -> Array:
        """π : (p,) the bodies' inertial parameters (``Inertia.toDynamicParameters``, in the
        joint frames) and the joints' armature, in :meth:`regressor`'s column order."""
        bodies = [self.tree.inertias[j].toDynamicParameters() for j in range(1, self.tree.njoints)]
        return np.concatenate([*bodies, np.asarray(self.tree.armature, dtype=float)])

    # -- the same quantities by Pinocchio's O(n) algorithms (the simulator's fast path) ---------

    def _single(self, a: Any, b: Any, c: Any) -> bool:
        """Whether the three arguments are one configuration each: (n,) float arrays (the
        checks a simulator's every call pays, so the cheapest that rule out a batch)."""
        return (
            type(a) is type(b) is type(c) is np.ndarray
            and a.ndim == b.ndim == c.ndim == 1
            and a.dtype.char == b.dtype.char == c.dtype.char == "d"
        )

    def inverse_dynamics(self, q: Array, dq: Array, ddq: Array) -> Array:
        """τ = B q̈ + C q̇ + F(q̇) + g by the recursive Newton–Euler algorithm : (..., n).

        Equal to :func:`robustarm.models.base.inverse_dynamics` (armature included).
        """
        if self._single(q, dq, ddq):  # the simulator's case: one call, no conversions
            tau = pin.rnea(self.tree, self._data, q, dq, ddq)  # a fresh array, not Data's
        else:

            def kernel(q_: Array, dq_: Array, ddq_: Array) -> Any:
                return pin.rnea(self.tree, self._data, q_, dq_, ddq_)

            tau = self._map(kernel, (self.n,), q, dq, ddq)
        return tau if self._frictionless else tau + self.joint_friction(dq)

    def forward_dynamics(self, q: Array, dq: Array, tau: Array) -> Array:
        """q̈ = B⁻¹(τ − C q̇ − F(q̇) − g) by the articulated-body algorithm : (..., n).

        Equal to :func:`robustarm.models.base.forward_dynamics` (armature included).
        """
        if not self._frictionless:
            tau = np.asarray(tau, dtype=float) - self.joint_friction(dq)
        if self._single(q, dq, tau):  # the simulator's case: one call, no conversions
            return pin.aba(self.tree, self._data, q, dq, tau)  # a fresh array, not Data's

        def kernel(q_: Array, dq_: Array, tau_: Array) -> Any:
            return pin.aba(self.tree, self._data, q_, dq_, tau_)

        return self._map(kernel, (self.n,), q, dq, tau)

    def mass_matrix_and_bias(self, q: Array, dq: Array) -> tuple[Array, Array]:
        """B(q) (n, n) and n(q, q̇) = C q̇ + F(q̇) + g (n,) for one configuration."""
        q, dq = np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        B = self.mass_matrix(q)
        nb = pin.nle(self.tree, self._data, q, dq)
        return B, nb if self._frictionless else nb + self.joint_friction(dq)

    def potential_energy(self, q: Array) -> Array:
        """U(q) : (...) [J] (eq. 2.38), zero with every centre of mass at the world origin."""

        def kernel(q_: Array) -> float:
            return float(pin.computePotentialEnergy(self.tree, self._data, q_))

        return self._map(kernel, (), q)

    # -- forward kinematics -----------------------------------------------------------------

    def joint_positions(self, q: Array) -> Array:
        """Origins of the joint frames 1..n in the world frame : (..., n, 3) [m].

        A prismatic joint's frame is the one after its displacement, as Pinocchio defines it.
        """

        def kernel(q_: Array) -> Array:
            pin.forwardKinematics(self.tree, self._data, q_)
            return np.array([self._data.oMi[j].translation for j in range(1, self.tree.njoints)])

        return self._map(kernel, (self.n, 3), q)

    def frame_position(self, q: Array, frame: str) -> Array:
        """Origin of the named frame in the world frame : (..., 3) [m]."""
        if not self.tree.existFrame(frame):
            raise RobotDescriptionError(f"frame {frame!r} is not a frame of the tree")
        frame_id = self.tree.getFrameId(frame)

        def kernel(q_: Array) -> Any:
            pin.forwardKinematics(self.tree, self._data, q_)
            return pin.updateFramePlacement(self.tree, self._data, frame_id).translation

        return self._map(kernel, (3,), q)

    def with_payload(self, mass: float) -> PinocchioModel:
        """A new model carrying a point mass [kg] at :attr:`tip_frame` (this one unchanged)."""
        if mass == 0:
            return self
        return with_payload(self, self.tip_frame, point_mass(mass))

    def tip_position(self, q: Array) -> Array:
        """Origin of :attr:`tip_frame` in the world frame : (..., 3) [m]."""
        return self.frame_position(q, self.tip_frame)


def with_payload(
    model: PinocchioModel,
    frame: str,
    payload: RigidBody,
    *,
    placement: Placement | None = None,
    name: str = "payload",
) -> PinocchioModel:
    """A new model with ``payload`` rigidly fixed to ``frame``; ``model`` is left unchanged.

    The payload's centre of mass and inertia are expressed in a frame ``name`` placed at
    ``placement`` in ``frame`` (default: the frame itself). Its inertia is added to the joint
    that carries ``frame``, so B, C, g and U all see it (eq. 2.34, 2.38).
    """
    tree = model.pinocchio_model()
    if not tree.existFrame(frame):
        raise RobotDescriptionError(f"frame {frame!r} is not a frame of the tree")
    if tree.existFrame(name):
        raise RobotDescriptionError(f"the tree already has a frame named {name!r}")
    frame_id = tree.getFrameId(frame)
    parent = tree.frames[frame_id]
    # The payload frame in the joint frame: the named frame's placement, then the offset.
    in_joint = parent.placement * se3(placement or Placement())
    tree.appendBodyToJoint(parent.parentJoint, spatial_inertia(payload), in_joint)
    tree.addBodyFrame(name, parent.parentJoint, in_joint, frame_id)
    return PinocchioModel(tree, model.joint_friction, model.tip_frame)
