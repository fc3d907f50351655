"""Linearity in the dynamic parameters for any serial chain (eq. 2.56–2.68): τ = Y(q, q̇, q̈) π.

π stacks, joint by joint, the 11 parameters of eq. 2.64 for the *augmented* link i (link i and
rotor i + 1, which rides on it at the origin of frame i, eq. 2.56), taken about the origin of
frame i and in frame i's axes::

    π_i = [m_i, m_i l_Cix, m_i l_Ciy, m_i l_Ciz, Î_ixx, Î_ixy, Î_ixz, Î_iyy, Î_iyz, Î_izz, I_mi]

Î_i is the augmented link's inertia tensor about the frame origin (Steiner, eq. 2.58); its
entries are stored as *tensor entries* (Î_ixy is the (x, y) entry, minus the product of
inertia of eq. 2.61). I_mi is rotor i's axial moment, booked with link i as the seed does.

The regressor does not reuse the model's assembly of eq. 2.34: it writes each augmented link's
kinetic energy with its frame origin's velocity, T_i = ½ Vᵢᵀ M_i(π_i) V_i (eq. 2.57), which is
linear in π_i, plus the rotor terms k_ri q̇_i I_mi z_{i−1}ᵀ ω_{i−1} + ½ k_ri² q̇_i² I_mi; so
``Y π`` against :func:`~robustarm.models.base.inverse_dynamics` is a real cross-check.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robustarm.models.lagrange.dh_chain import DHChain
from robustarm.models.lagrange.dh_kinematics import (
    Frames,
    axis_partials,
    forward_kinematics,
    jacobian,
    jacobian_partials,
    rotation_generators,
    spatial_partials,
)
from robustarm.models.lagrange.kinetic_terms import (
    coriolis_product,
    quadratic_partials,
    quadratic_terms,
)
from robustarm.types import Array

PARAMETERS_PER_JOINT = (
    "m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz", "Im",
)  # fmt: skip
"""The names of π_i's entries (eq. 2.64); joint i's are suffixed ``_i`` (1-based)."""

_TENSOR_ENTRIES = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))

# Which parameter of a joint represents a group of dependent ones: inertias first, masses last,
# as the classical regrouping does (the mass of link i goes into the inertias of link i − 1).
_PRIORITY = ("Izz", "Iyy", "Ixx", "Iyz", "Ixz", "Ixy", "mx", "my", "mz", "m", "Im")


def inertia_first_order(names: Sequence[str]) -> list[int]:
    """Column indices of π's entries (names like "Izz_2") ordered joint by joint, inertias before
    first moments before masses, rotor inertia last: the ``order`` for
    :func:`~robustarm.models.base_parameters.base_parameters` that picks the classical base
    parameters (ZZ1R, MX1R, ...) as representatives."""

    def key(j: int) -> tuple[int, int]:
        name, joint = names[j].rsplit("_", 1)
        return int(joint), _PRIORITY.index(name)

    return sorted(range(len(names)), key=key)


def parameter_names(n: int) -> tuple[str, ...]:
    """The 11 n names of π, e.g. ("m_1", "mx_1", ..., "Im_n")."""
    return tuple(f"{name}_{i + 1}" for i in range(n) for name in PARAMETERS_PER_JOINT)


def standard_parameters(chain: DHChain) -> Array:
    """π : (11 n,) of eq. 2.64 from the chain's links and rotors (eq. 2.56–2.61)."""
    blocks = []
    for i, link in enumerate(chain.links):
        r = np.asarray(link.com)
        mass = link.mass
        # eq. 2.58: the tensor about the frame origin, I_C + m Sᵀ(r) S(r).
        inertia = np.asarray(link.inertia) + mass * (r @ r * np.eye(3) - np.outer(r, r))
        if i + 1 < chain.n:  # rotor i + 2 rides on link i + 1 at its frame origin, axis z
            rotor = chain.rotors[i + 1]
            mass = mass + rotor.mass
            inertia = inertia + np.diag(
                [rotor.transverse_inertia, rotor.transverse_inertia, rotor.inertia]
            )
        blocks.append(
            [mass, *(link.mass * r)]
            + [inertia[a, b] for a, b in _TENSOR_ENTRIES]
            + [chain.rotors[i].inertia]
        )
    return np.array(blocks, dtype=float).reshape(-1)


def _link_basis(R: Array) -> Array:
    """∂M_i/∂π_i for the 10 link parameters : (..., 10, 6, 6), M_i the spatial inertia about
    frame i's origin in base axes: [[m 1, −S(R h)], [S(R h), R Î Rᵀ]]."""
    batch = R.shape[:-2]
    basis = np.zeros((*batch, 10, 6, 6))
    basis[..., 0, :3, :3] = np.eye(3)
    for a in range(3):  # first moment along frame axis a: R h = Σ_a h_a u_a, u_a = R e_a
        u = R[..., :, a]
        zero = np.zeros_like(u[..., 0])
        S = np.stack(
            [
                np.stack([zero, -u[..., 2], u[..., 1]], axis=-1),
                np.stack([u[..., 2], zero, -u[..., 0]], axis=-1),
                np.stack([-u[..., 1], u[..., 0], zero], axis=-1),
            ],
            axis=-2,
        )
        basis[..., 1 + a, :3, 3:] = -S
        basis[..., 1 + a, 3:, :3] = S
    for e, (a, b) in enumerate(_TENSOR_ENTRIES):
        outer = np.einsum("...i,...j->...ij", R[..., :, a], R[..., :, b])
        basis[..., 4 + e, 3:, 3:] = outer if a == b else outer + np.swapaxes(outer, -1, -2)
    return basis


def _columns(B: Array, dB: Array, g: Array, dq: Array, ddq: Array) -> Array:
    """τ per unit parameter : (..., p, n) = B q̈ + C q̇ + g for stacks B : (..., p, n, n),
    dB : (..., p, k, n, n), g : (..., p, n)."""
    inertial = np.einsum("...pij,...j->...pi", B, ddq)
    return inertial + coriolis_product(dB, dq[..., None, :]) + g


def _single(frames: Frames, frame: int, p: int) -> tuple[Array, Array]:
    """J : (..., p, 6, n) and ∂J : (..., p, k, 6, n) of frame ``frame``'s origin, repeated for
    the p parameters that share it."""
    origin = frames.p[..., frame : frame + 1, :]
    J = jacobian(frames, [frame], origin)
    dJ = jacobian_partials(frames, [frame], origin, J)
    return (
        np.broadcast_to(J, (*J.shape[:-3], p, *J.shape[-2:])),
        np.broadcast_to(dJ, (*dJ.shape[:-4], p, *dJ.shape[-3:])),
    )


def chain_regressor(chain: DHChain, q: Array, dq: Array, ddq: Array) -> Array:
    """Y(q, q̇, q̈) : (..., n, 11 n) with τ = Y π (eq. 2.67–2.68), friction excluded.

    Depends on the geometry, the gear ratios and g_0 only, not on masses or inertias.
    """
    q, dq, ddq = (np.asarray(x, dtype=float) for x in (q, dq, ddq))
    q, dq, ddq = np.broadcast_arrays(q, dq, ddq)
    n, batch = chain.n, q.shape[:-1]
    frames = forward_kinematics(chain.joints, q)
    g0 = np.asarray(chain.gravity_vector)
    dz = axis_partials(frames)
    columns = []
    for i in range(n):
        f = i + 1  # augmented link i + 1 is fixed to frame i + 1
        J, dJ = _single(frames, f, 10)
        G = rotation_generators(frames, [f])  # (..., 1, k, 3, 3)
        M = _link_basis(frames.R[..., f, :, :])  # (..., 10, 6, 6)
        B, dB = quadratic_terms(J, M), quadratic_partials(J, dJ, M, spatial_partials(G, M))
        # U_i = −g_0ᵀ (m_i p_i + R_i h_i) (eq. 2.62); ∂(R_i e_a)/∂q_k = G_k R_i e_a.
        g = np.zeros((*batch, 10, n))
        g[..., 0, :] = -np.einsum("a,...ai->...i", g0, J[..., 0, :3, :])
        g[..., 1:4, :] = -np.einsum(
            "x,...kxy,...ya->...ak", g0, G[..., 0, :, :, :], frames.R[..., f, :, :]
        )
        columns.append(_columns(B, dB, g, dq, ddq))
        # Rotor i + 1 on frame i: the part of ½ ω_mᵀ I_m ω_m beyond ½ ω_iᵀ I_m ω_i (the latter
        # is in augmented link i's tensor), per unit I_m: J_mᵀ W J_m − J_iᵀ W J_i, W = z zᵀ.
        k_r = chain.rotors[i].gear_ratio
        Ji, dJi = _single(frames, i, 1)
        Jm, dJm = Ji.copy(), dJi.copy()
        Jm[..., 3:, i] += k_r * frames.axes[..., None, i, :]
        dJm[..., 3:, i] += k_r * dz[..., None, :, i, :]
        z = frames.axes[..., i, :]
        W = np.zeros((*batch, 1, 6, 6))
        W[..., 0, 3:, 3:] = np.einsum("...a,...b->...ab", z, z)
        dW = spatial_partials(rotation_generators(frames, [i]), W)
        B = quadratic_terms(Jm, W) - quadratic_terms(Ji, W)
        dB = quadratic_partials(Jm, dJm, W, dW) - quadratic_partials(Ji, dJi, W, dW)
        columns.append(_columns(B, dB, np.zeros((*batch, 1, n)), dq, ddq))
    return np.swapaxes(np.concatenate(columns, axis=-2), -1, -2)
