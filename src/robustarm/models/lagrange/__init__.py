"""Any serial manipulator's dynamic model by the Lagrange formulation of §2.1, motors included.

B(q) is assembled body by body as eq. 2.34 from each link's centre-of-mass Jacobian and each
rotor's Jacobian (eq. 2.29–2.31, whose angular part carries k_ri z_{i−1} in column i: this is
what puts k_r2 I_m2 off the diagonal of the two-link's B, eq. 2.69 b12). g(q) is eq. 2.45,
U(q) eq. 2.38, and C(q, q̇) the Christoffel form of eq. 2.50–2.51 built from *analytic* partial
derivatives ∂B/∂q_k (:mod:`robustarm.models.lagrange.dh_kinematics`), not finite differences, so C
is
exact to round-off and costs one pass over the bodies (:mod:`robustarm.models.lagrange.bodies`).

Everything broadcasts over leading batch axes: ``q : (..., n)`` gives ``B : (..., n, n)``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from robustarm.models.closed_form.scara import ScaraParams, params_from_geometry
from robustarm.models.closed_form.two_link import TwoLinkParams
from robustarm.models.friction import Friction
from robustarm.models.lagrange.bodies import BodyTable, Configuration
from robustarm.models.lagrange.dh_chain import DHChain
from robustarm.models.lagrange.motor_scara import MotorScaraParams, motor_scara_dh_chain
from robustarm.models.lagrange.regressor import chain_regressor, standard_parameters
from robustarm.models.lagrange.robots import scara_dh_chain, two_link_dh_chain
from robustarm.models.scara_geometry import JOINT_NAMES as SCARA_JOINT_NAMES
from robustarm.models.scara_geometry import REAL
from robustarm.types import Array


class _LastConfiguration:
    """A one-entry memo: the configuration at the last q asked for.

    forward_dynamics asks B, C and g at the same q, and a controller then asks them again at
    the sample; without it each call redid the kinematics (about half of a call's time). It
    is a cache of a pure function of q, so the model stays a value: equal models compare
    equal whatever their memos hold.
    """

    __slots__ = ("entry",)

    def __init__(self) -> None:
        self.entry: tuple[tuple[tuple[int, ...], bytes], Configuration] | None = None


@dataclass(frozen=True)
class LagrangianChain:
    """A :class:`~robustarm.models.base.Model` of the serial chain ``chain`` (eq. 2.48).

    joint_friction : F_v q̇ + F_s sgn(q̇) (eq. 2.48); payload : a point mass [kg] at the
    origin of the last DH frame (the tip of the last link), on top of what the chain's links
    already carry; joint_names : one per joint (default "joint 1" … "joint n"). The regressor
    and the standard parameter vector of eq. 2.64 come with it (:meth:`regressor`,
    :meth:`parameter_vector`), with the payload lumped into the last link.
    """

    chain: DHChain
    joint_friction: Friction = field(default_factory=Friction)
    payload: float = 0.0
    joint_names: tuple[str, ...] = ()
    loaded_chain: DHChain = field(init=False, repr=False, compare=False)
    _table: BodyTable = field(init=False, repr=False, compare=False)
    _memo: _LastConfiguration = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = self.chain.n
        self.joint_friction.check_size(n)
        payload = float(self.payload)
        if not (np.isfinite(payload) and payload >= 0):
            raise ValueError(f"payload = {self.payload!r}: expected a mass >= 0 [kg]")
        object.__setattr__(self, "payload", payload)
        names = tuple(self.joint_names) or tuple(f"joint {i + 1}" for i in range(n))
        if len(names) != n:
            raise ValueError(f"{len(names)} joint names for {n} joints")
        object.__setattr__(self, "joint_names", names)
        loaded = self.chain
        if payload > 0:  # (lumping zero would only re-round the last link's numbers)
            *links, last = self.chain.links
            tip = last.with_point_mass(payload, (0.0, 0.0, 0.0))
            loaded = dataclasses.replace(self.chain, links=(*links, tip))
        object.__setattr__(self, "loaded_chain", loaded)
        object.__setattr__(self, "_table", BodyTable.of(loaded))
        object.__setattr__(self, "_memo", _LastConfiguration())

    # --- the robots of the seed, and a SCARA with motors -------------------------------------
    @classmethod
    def two_link(
        cls, params: TwoLinkParams, *, joint_friction: Friction | None = None
    ) -> LagrangianChain:
        """The seed's two-link arm of §2.2 (frames at the link tips, rotor 2 on link 1); its
        m_p becomes the payload, so :meth:`with_payload` replaces it as the closed form's does."""
        arm = two_link_dh_chain(dataclasses.replace(params, m_p=0.0))
        return cls(arm, joint_friction or Friction(), params.m_p)

    @classmethod
    def scara(
        cls, params: ScaraParams | None = None, *, joint_friction: Friction | None = None
    ) -> LagrangianChain:
        """The seed's SCARA of §4.1–4.2 from the closed form's parameters (default: the real
        tree, ``params_from_geometry(REAL)``); its m_p becomes the payload."""
        p = params or params_from_geometry(REAL)
        arm = scara_dh_chain(dataclasses.replace(p, m_p=0.0))
        return cls(arm, joint_friction or Friction(), p.m_p, SCARA_JOINT_NAMES)

    @classmethod
    def motor_scara(
        cls, params: MotorScaraParams | None = None, *, joint_friction: Friction | None = None
    ) -> LagrangianChain:
        """A SCARA with motors, RRPR (see
        :class:`~robustarm.models.lagrange.motor_scara.MotorScaraParams`)."""
        return cls(motor_scara_dh_chain(params or MotorScaraParams()), joint_friction or Friction())

    def with_payload(self, mass: float) -> LagrangianChain:
        """The same arm carrying a point mass [kg] at the tip of its last link (replacing any
        payload it carried)."""
        return dataclasses.replace(self, payload=mass)

    @property
    def n(self) -> int:
        return self.chain.n

    @property
    def joint_units(self) -> tuple[str, ...]:
        return tuple("rad" if r else "m" for r in self.chain.revolute)

    def joint_positions(self, q: Array) -> Array:
        """Origins of the DH frames 0 … n (the base, each joint, the tip) : (..., n+1, 3) [m]."""
        from robustarm.models.lagrange.dh_kinematics import forward_kinematics

        return forward_kinematics(self.chain.joints, np.asarray(q, dtype=float)).p.copy()

    def _at(self, q: Array) -> Configuration:
        q = np.asarray(q, dtype=float)
        key = (q.shape, q.tobytes())
        entry = self._memo.entry
        if entry is None or entry[0] != key:
            entry = (key, self._table.at(q))
            self._memo.entry = entry  # one assignment: a reader sees the old entry or the new
        return entry[1]

    # --- the Model protocol (copies: callers may write into what they get) -------------------
    def mass_matrix(self, q: Array) -> Array:
        """B(q) : (..., n, n) (eq. 2.34)."""
        return self._at(q).mass_matrix.copy()

    def mass_matrix_partials(self, q: Array) -> Array:
        """∂B/∂q_k : (..., k, n, n), analytic."""
        return self._at(q).mass_matrix_partials.copy()

    def christoffel_symbols(self, q: Array) -> Array:
        """c_ijk : (..., n, n, n) (eq. 2.51), from analytic ∂B/∂q."""
        return self._at(q).christoffel_symbols.copy()

    def coriolis(self, q: Array, dq: Array) -> Array:
        """C(q, q̇) : (..., n, n), c_ij = Σ_k c_ijk q̇_k (eq. 2.50)."""
        dq = np.asarray(dq, dtype=float)
        return np.einsum("...ijk,...k->...ij", self._at(q).christoffel_symbols, dq)

    def gravity(self, q: Array) -> Array:
        """g(q) : (..., n) (eq. 2.45)."""
        return self._at(q).gravity.copy()

    def potential_energy(self, q: Array) -> Array:
        """U(q) : (...) [J] (eq. 2.38), zero with every body at the base origin."""
        return self._at(q).potential_energy.copy()

    def friction(self, dq: Array) -> Array:
        return self.joint_friction(dq)

    # --- linearity in the dynamic parameters (eq. 2.64–2.68) --------------------------------
    def regressor(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Y(q, q̇, q̈) : (..., n, 11 n) with τ − friction = Y π (eq. 2.67–2.68)."""
        return chain_regressor(self.loaded_chain, q, dq, ddq)

    def parameter_vector(self) -> Array:
        """π : (11 n,) of eq. 2.64, joint by joint (see
        :data:`~robustarm.models.lagrange.regressor.PARAMETERS_PER_JOINT`), payload included."""
        return standard_parameters(self.loaded_chain)
