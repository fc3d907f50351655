"""Forward kinematics of a DH chain, geometric Jacobians (eq. 2.20–2.23, 2.29–2.31) and their
exact partial derivatives with respect to q.

The partials are analytic, from the rules for anything rigidly attached to frame f (f = 0 … n):
joint k (0-based, axis z_k through o_k) moves it only when k < f, and then

* revolute:  ∂u/∂q_k = z_k × u for a direction u,   ∂p/∂q_k = z_k × (p − o_k) for a point p;
* prismatic: ∂u/∂q_k = 0,                          ∂p/∂q_k = z_k.

A tensor X in base coordinates attached to frame f changes as ∂X/∂q_k = G_k X − X G_k with
G_k = S(z_k) for revolute k < f (zero otherwise), S the cross-product matrix.

Indices are 0-based: joint k is the seed's joint k + 1, its axis is z_k (the seed's z_{k}, with
frame k the seed's frame k), and link k + 1 is fixed to frame k + 1. Shapes: ``q : (..., n)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from robustarm.models.lagrange.dh_chain import DHJoint
from robustarm.types import Array

FrameIndices = Sequence[int] | NDArray[np.int_]
"""(b,) : the frame each body is fixed to."""


@dataclass(frozen=True)
class Frames:
    """The DH frames 0 … n at one configuration (or a batch).

    R : (..., n+1, 3, 3) orientation of frame i in the base frame; p : (..., n+1, 3) its origin
    [m]; revolute : (n,) joint types.
    """

    R: Array
    p: Array
    revolute: NDArray[np.bool_]

    @property
    def n(self) -> int:
        return len(self.revolute)

    @property
    def axes(self) -> Array:
        """z_0 … z_{n−1} : (..., n, 3), the joint axes."""
        return self.R[..., : self.n, :, 2]

    @property
    def axis_points(self) -> Array:
        """o_0 … o_{n−1} : (..., n, 3), a point on each joint axis (the frame origins) [m]."""
        return self.p[..., : self.n, :]


@dataclass(frozen=True)
class DHTable:
    """A chain's DH table as arrays (n,), built once: the model evaluates the kinematics
    thousands of times per simulated second, and rebuilding these from the joints each time
    cost more than the trigonometry.

    a, d, theta : the constant DH parameters; cos_alpha, sin_alpha : of the twists α_i;
    revolute : the joint types.
    """

    a: Array
    d: Array
    theta: Array
    cos_alpha: Array
    sin_alpha: Array
    revolute: NDArray[np.bool_]

    @classmethod
    def of(cls, joints: Sequence[DHJoint]) -> DHTable:
        def column(name: str) -> Array:
            return np.array([getattr(j, name) for j in joints], dtype=float)

        alpha = column("alpha")
        revolute = np.array([j.kind == "revolute" for j in joints], dtype=bool)
        return cls(
            column("a"), column("d"), column("theta"), np.cos(alpha), np.sin(alpha), revolute
        )


def forward_kinematics(joints: Sequence[DHJoint] | DHTable, q: Array) -> Frames:
    """Frames 0 … n from A_i = Rot_z(ϑ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i)."""
    table = joints if isinstance(joints, DHTable) else DHTable.of(joints)
    q = np.asarray(q)
    rev = table.revolute
    th = table.theta + np.where(rev, q, 0.0)
    dd = table.d + np.where(rev, 0.0, q)
    ct, st = np.cos(th), np.sin(th)
    ca, sa = table.cos_alpha, table.sin_alpha
    batch, n = th.shape[:-1], len(rev)
    # Filled entry by entry: nested np.stack calls cost more than the arithmetic here.
    R_local = np.zeros((*batch, n, 3, 3))
    R_local[..., 0, 0], R_local[..., 0, 1], R_local[..., 0, 2] = ct, -st * ca, st * sa
    R_local[..., 1, 0], R_local[..., 1, 1], R_local[..., 1, 2] = st, ct * ca, -ct * sa
    R_local[..., 2, 1], R_local[..., 2, 2] = sa, ca
    p_local = np.empty((*batch, n, 3))
    p_local[..., 0], p_local[..., 1], p_local[..., 2] = table.a * ct, table.a * st, dd
    R = np.empty((*batch, n + 1, 3, 3))
    p = np.empty((*batch, n + 1, 3))
    R[..., 0, :, :], p[..., 0, :] = np.eye(3), 0.0
    for i in range(n):
        p[..., i + 1, :] = p[..., i, :] + (R[..., i, :, :] @ p_local[..., i, :, None])[..., 0]
        R[..., i + 1, :, :] = R[..., i, :, :] @ R_local[..., i, :, :]
    return Frames(R, p, rev)


def _cross(a: Array, b: Array) -> Array:
    """a × b over the last axis, broadcasting (np.cross costs several times more in overhead
    on these small arrays, and the model calls it thousands of times per simulated second)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    out[..., 0], out[..., 1], out[..., 2] = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
    return out


def _skew(u: Array) -> Array:
    """S(u) : (..., 3, 3) with S(u) v = u × v."""
    S = np.zeros((*u.shape, 3), dtype=u.dtype)
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -u[..., 2], u[..., 1], -u[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = u[..., 2], -u[..., 1], u[..., 0]
    return S


def _moves(frames: Frames, frame: NDArray[np.int_]) -> NDArray[np.bool_]:
    """(b, n) : which joints move a body fixed to frame[b] (joints k < frame[b])."""
    return np.arange(frames.n)[None, :] < np.asarray(frame)[:, None]


def jacobian(frames: Frames, frame: FrameIndices, point: Array) -> Array:
    """Geometric Jacobians [J_P; J_O] : (..., b, 6, n) of points (..., b, 3), point b fixed to
    frame[b].

    Column k: revolute [z_k × (p − o_k); z_k], prismatic [z_k; 0], zero for k ≥ frame[b]
    (eq. 2.22–2.23).
    """
    z, o, rev = frames.axes[..., None, :, :], frames.axis_points[..., None, :, :], frames.revolute
    moved = _moves(frames, np.asarray(frame))[..., None]  # (b, k, 1)
    lever = point[..., :, None, :] - o  # (..., b, k, 3)
    jp = np.where(rev[:, None], _cross(z, lever), z) * moved
    jo = z * (rev[:, None] & moved)
    return np.concatenate([np.swapaxes(jp, -1, -2), np.swapaxes(jo, -1, -2)], axis=-2)


def axis_partials(frames: Frames) -> Array:
    """∂z_j/∂q_k : (..., k, j, 3) = z_k × z_j for revolute k < j, else 0."""
    z, rev = frames.axes, frames.revolute
    n = frames.n
    mask = (np.arange(n)[:, None] < np.arange(n)[None, :]) & rev[:, None]  # [k, j]
    return _cross(z[..., :, None, :], z[..., None, :, :]) * mask[..., None]


def _origin_partials(frames: Frames) -> Array:
    """∂o_j/∂q_k : (..., k, j, 3), column k of the Jacobian of o_j (fixed to frame j)."""
    z, o, rev = frames.axes, frames.axis_points, frames.revolute
    n = frames.n
    lever = o[..., None, :, :] - o[..., :, None, :]  # [k, j] = o_j − o_k
    zk = np.broadcast_to(z[..., :, None, :], lever.shape)
    d = np.where(rev[:, None, None], _cross(zk, lever), zk)
    return d * (np.arange(n)[:, None] < np.arange(n)[None, :])[..., None]


def jacobian_partials(frames: Frames, frame: FrameIndices, point: Array, J: Array) -> Array:
    """∂J/∂q_k : (..., b, k, 6, n) of J = :func:`jacobian` (frames, frame, point)."""
    z, o, rev = frames.axes, frames.axis_points, frames.revolute
    moved = _moves(frames, np.asarray(frame))[:, None, :, None]  # (b, 1, j, 1)
    dz = axis_partials(frames)[..., None, :, :, :]  # (..., 1, k, j, 3)
    # ∂p/∂q_k is column k of J_P; ∂(p − o_j)/∂q_k = ∂p/∂q_k − ∂o_j/∂q_k.
    dp = np.swapaxes(J[..., :3, :], -1, -2)  # (..., b, k, 3)
    dlever = dp[..., :, :, None, :] - _origin_partials(frames)[..., None, :, :, :]
    lever = (point[..., :, None, :] - o[..., None, :, :])[..., :, None, :, :]  # (..., b, 1, j, 3)
    revolute_column = _cross(dz, lever) + _cross(z[..., None, None, :, :], dlever)
    djp = np.where(rev[:, None], revolute_column, dz) * moved
    djo = dz * (rev[:, None] & moved)
    return np.concatenate([np.swapaxes(djp, -1, -2), np.swapaxes(djo, -1, -2)], axis=-2)


def rotation_generators(frames: Frames, frame: FrameIndices) -> Array:
    """G_k : (..., b, k, 3, 3) with ∂u/∂q_k = G_k u for any direction u fixed to frame[b].

    G_k = S(z_k) for a revolute joint k < frame[b], else 0 (see the module docstring).
    """
    S = _skew(frames.axes)  # (..., k, 3, 3)
    mask = frames.revolute & _moves(frames, np.asarray(frame))  # (b, k)
    return S[..., None, :, :, :] * mask[..., None, None]


def spatial_partials(G: Array, M: Array) -> Array:
    """∂M/∂q_k : (..., k, 6, 6) of 6 × 6 tensors M : (..., 6, 6) fixed to a frame.

    G : (..., k, 3, 3) from :func:`rotation_generators` (leading axes broadcast against M's).
    Each 3 × 3 block turns with the frame, so ∂M = Ĝ M − M Ĝ with Ĝ = blockdiag(G, G).
    """
    zero = np.zeros_like(G)
    G6 = np.concatenate(
        [np.concatenate([G, zero], axis=-1), np.concatenate([zero, G], axis=-1)], axis=-2
    )
    M = M[..., None, :, :]
    return G6 @ M - M @ G6
