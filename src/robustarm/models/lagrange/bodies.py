"""The rigid bodies of eq. 2.34 for a serial chain, and everything of them at one configuration.

:class:`BodyTable` turns a :class:`~robustarm.models.lagrange.dh_chain.DHChain` into arrays
once
(links, then rotors: 2n bodies); :meth:`BodyTable.at` evaluates them at q, giving a
:class:`Configuration` whose quantities (Jacobians, B, ∂B/∂q, the Christoffel symbols, g, U)
are each computed on first use and then kept. A simulator asks B, C and g at the same q in
every integrator stage, and all three start from the same frames and Jacobians.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from robustarm.models.lagrange.dh_chain import DHChain
from robustarm.models.lagrange.dh_kinematics import (
    DHTable,
    Frames,
    axis_partials,
    forward_kinematics,
    jacobian,
    jacobian_partials,
    rotation_generators,
    spatial_partials,
)
from robustarm.models.lagrange.kinetic_terms import (
    christoffel_from_partials,
    quadratic_partials,
    quadratic_terms,
)
from robustarm.types import Array


@dataclass(frozen=True)
class BodyTable:
    """A chain's 2n bodies as arrays, links then rotors (rotor i + 1 sits at the origin of
    frame i and spins about z_i, eq. 2.26–2.27).

    dh : the DH table; frame : (2n,) the frame each body is fixed to; mass : (2n,) [kg];
    link_com : (n, 3) [m] and link_inertia : (n, 3, 3) [kg·m²] in the links' own frames;
    rotor_axial, rotor_transverse : (n,) the rotors' moments [kg·m²]; gear : (2n, n) the k_r
    of a rotor's extra angular column (eq. 2.31), zero for links; gravity : (3,) g_0 [m/s²].
    """

    dh: DHTable
    frame: NDArray[np.int_]
    mass: Array
    link_com: Array
    link_inertia: Array
    rotor_axial: Array
    rotor_transverse: Array
    gear: Array
    gravity: Array

    @classmethod
    def of(cls, chain: DHChain) -> BodyTable:
        n = chain.n
        gear = np.zeros((2 * n, n))
        gear[n + np.arange(n), np.arange(n)] = [r.gear_ratio for r in chain.rotors]
        return cls(
            dh=DHTable.of(chain.joints),
            frame=np.concatenate([np.arange(1, n + 1), np.arange(n)]),
            mass=np.array([link.mass for link in chain.links] + [r.mass for r in chain.rotors]),
            link_com=np.array([link.com for link in chain.links]),
            link_inertia=np.array([link.inertia for link in chain.links]),
            rotor_axial=np.array([r.inertia for r in chain.rotors]),
            rotor_transverse=np.array([r.transverse_inertia for r in chain.rotors]),
            gear=gear,
            gravity=np.asarray(chain.gravity_vector),
        )

    def at(self, q: Array) -> Configuration:
        """The bodies at q : (..., n)."""
        return Configuration(self, np.asarray(q, dtype=float))


class Configuration:
    """The chain's bodies at one q (or a batch), and what follows from them, each computed
    once on first use. Treat the arrays as read-only: they are shared between calls.

    frames : the DH frames; com : (..., 2n, 3) the bodies' centres of mass [m]; M : (..., 2n,
    6, 6) their spatial inertias about them, in base axes.
    """

    def __init__(self, table: BodyTable, q: Array) -> None:
        self.table = table
        self.frames: Frames = forward_kinematics(table.dh, q)
        R_links = self.frames.R[..., 1:, :, :]  # link i + 1 is fixed to frame i + 1
        com_links = self.frames.p[..., 1:, :] + (R_links @ table.link_com[:, :, None])[..., 0]
        I_links = R_links @ table.link_inertia @ np.swapaxes(R_links, -1, -2)  # eq. 2.18
        # Axially symmetric rotors: R_m I_m R_mᵀ = I_t 1 + (I_m − I_t) z zᵀ whatever the spin.
        z = self.frames.axes
        I_rotors = table.rotor_transverse[:, None, None] * np.eye(3) + (
            table.rotor_axial - table.rotor_transverse
        )[:, None, None] * (z[..., :, None] * z[..., None, :])
        self.com = np.concatenate([com_links, self.frames.axis_points], axis=-2)
        inertia = np.concatenate([I_links, I_rotors], axis=-3)
        self.M = np.zeros((*inertia.shape[:-2], 6, 6))
        self.M[..., :3, :3] = table.mass[:, None, None] * np.eye(3)
        self.M[..., 3:, 3:] = inertia

    @cached_property
    def jacobian(self) -> Array:
        """J : (..., 2n, 6, n), the rotors' angular part ω_mi = ω_{i−1} + k_ri q̇_i z_{i−1}
        (eq. 2.27, 2.31)."""
        J = jacobian(self.frames, self.table.frame, self.com)
        J[..., 3:, :] += np.einsum("bj,...jx->...bxj", self.table.gear, self.frames.axes)
        return J

    @cached_property
    def jacobian_partials(self) -> Array:
        """∂J/∂q_k : (..., 2n, k, 6, n) of :attr:`jacobian`."""
        dJ = jacobian_partials(self.frames, self.table.frame, self.com, self.jacobian)
        dJ[..., 3:, :] += np.einsum(
            "bj,...kjx->...bkxj", self.table.gear, axis_partials(self.frames)
        )
        return dJ

    @cached_property
    def mass_matrix(self) -> Array:
        """B(q) : (..., n, n) = Σ Jᵀ M J (eq. 2.34)."""
        return quadratic_terms(self.jacobian, self.M).sum(axis=-3)

    @cached_property
    def mass_matrix_partials(self) -> Array:
        """∂B/∂q_k : (..., k, n, n), analytic (from ∂J/∂q_k and ∂M/∂q_k of every body)."""
        dM = spatial_partials(rotation_generators(self.frames, self.table.frame), self.M)
        return quadratic_partials(self.jacobian, self.jacobian_partials, self.M, dM).sum(axis=-4)

    @cached_property
    def christoffel_symbols(self) -> Array:
        """c_ijk : (..., n, n, n) (eq. 2.51)."""
        return christoffel_from_partials(self.mass_matrix_partials)

    @cached_property
    def gravity(self) -> Array:
        """g(q) : (..., n) = −Σ m g_0ᵀ J_P (eq. 2.45)."""
        JP = self.jacobian[..., :3, :]
        return -np.einsum("b,a,...bai->...i", self.table.mass, self.table.gravity, JP)

    @cached_property
    def potential_energy(self) -> Array:
        """U(q) : (...) [J] = −Σ m g_0ᵀ p_C (eq. 2.38), zero with every body at the base
        origin."""
        return -np.einsum("b,a,...ba->...", self.table.mass, self.table.gravity, self.com)
