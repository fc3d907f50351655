"""Robust inverse dynamics with a unit-vector term (§3.2, eq. 3.20–3.27, 3.34, 3.41).

u = B̂(q) y + n̂(q, q̇),  y = q̈_d + K_D q̃̇ + K_P q̃ + w,  ξ = [q̃; q̃̇],  z = Dᵀ Q ξ,
w = ρ z/‖z‖ (eq. 3.26), or ρ z/ε inside the boundary layer ‖z‖ < ε (eq. 3.41).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    as_gain_matrix,
    inverse_dynamics_torque,
    outer_loop,
    tracking_error,
)
from robustarm.control.lyapunov import lyapunov_matrix
from robustarm.control.rho import RhoLaw
from robustarm.models.base import Array, Model
from robustarm.trajectories import Reference

VdotSource = Literal["plant_acceleration", "difference"]
VDOT_SOURCES: tuple[VdotSource, ...] = ("plant_acceleration", "difference")


def unit_vector_term(z: Array, rho: float, epsilon: float) -> Array:
    """w of eq. 3.26 (ε = 0) or eq. 3.41 (ε > 0) : (n,). w = 0 where z = 0."""
    norm = float(np.linalg.norm(z))
    if norm >= epsilon and norm > 0:
        return rho * z / norm
    if epsilon > 0:
        return rho * z / epsilon
    return np.zeros_like(z)


@dataclass(frozen=True)
class RobustState:
    """ρ, the Lyapunov function V = ξᵀQξ (eq. 3.22), its rate V̇, z = DᵀQξ and w."""

    rho: float
    V: float
    Vdot: float
    z: Array
    w: Array
    t: float = field(default=float("nan"), metadata={"log": False})  # time of this sample [s]


@dataclass(frozen=True)
class RobustInverseDynamics:
    """The robust controller of §3.2 with any :mod:`~robustarm.control.rho` law.

    model : the controller's model (B̂, n̂); Kp, Kd : (n,) or (n, n) gains; P : (2n, 2n)
    symmetric positive definite matrix of eq. 3.24 (default I); rho_law : FixedRho, BoundRho or
    AdaptiveRho; epsilon : boundary-layer width of eq. 3.41 (0 gives the pure unit vector);
    vdot_source : where V̇ comes from — ``"plant_acceleration"`` (V̇ = 2ξ̇ᵀQξ with the plant's
    true q̈ at the sample under the torque about to be applied, the privileged signal a
    continuous-time simulation like the seed's has for free) or ``"difference"``
    ((V_k − V_{k−1})/T_s, no acceleration sensor needed).
    """

    model: Model
    Kp: Array
    Kd: Array
    rho_law: RhoLaw
    P: Array | None = None
    epsilon: float = 0.0
    vdot_source: VdotSource = "plant_acceleration"
    Q: Array = field(init=False, repr=False)
    K_norm: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = self.model.n
        object.__setattr__(self, "Kp", as_gain_matrix("Kp", self.Kp, n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, n))
        P = np.eye(2 * n) if self.P is None else np.asarray(self.P, dtype=float)
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "Q", lyapunov_matrix(self.Kp, self.Kd, P))
        object.__setattr__(self, "K_norm", float(np.linalg.norm(np.hstack([self.Kp, self.Kd]), 2)))
        if not self.epsilon >= 0:
            raise ValueError(f"epsilon = {self.epsilon!r}: expected a non-negative width")
        if self.vdot_source not in VDOT_SOURCES:
            raise ValueError(f"vdot_source = {self.vdot_source!r}: expected one of {VDOT_SOURCES}")

    @property
    def needs_plant_acceleration(self) -> bool:
        return self.vdot_source == "plant_acceleration"

    def _xi(self, q: Array, dq: Array, ref: Reference) -> tuple[Array, Array, Array]:
        e, de = tracking_error(q, dq, ref)
        return e, de, np.concatenate([e, de])

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> RobustState:
        n = self.model.n
        _, _, xi = self._xi(q0, dq0, ref0)
        Qxi = self.Q @ xi
        return RobustState(
            rho=self.rho_law.initial(),
            V=float(xi @ Qxi),
            Vdot=0.0,
            z=Qxi[n:],
            w=np.zeros(n),
        )

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: RobustState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, RobustState]:
        n = self.model.n
        e, de, xi = self._xi(q, dq, ref)
        Qxi = self.Q @ xi
        V = float(xi @ Qxi)
        z = Qxi[n:]  # z = Dᵀ Q ξ picks the last n rows
        y_pd = outer_loop(self.Kp, self.Kd, ref, e, de)
        dt = t - state.t if np.isfinite(state.t) else 0.0
        if self.vdot_source == "plant_acceleration":
            if plant_acceleration is None:
                raise ValueError("vdot_source 'plant_acceleration' needs plant_acceleration")
            # V̇ of eq. 3.23 at this sample, under the torque the current ρ gives: explicit Euler
            # of ρ̇ = K·[V̇ > 0] (using the torque held since the last sample instead would
            # lag one period and read the unit vector's switching as V̇ > 0).
            w_now = unit_vector_term(z, state.rho, self.epsilon)
            tau_now = inverse_dynamics_torque(self.model, q, dq, y_pd + w_now)
            xi_dot = np.concatenate([de, ref.ddq - plant_acceleration(tau_now)])
            Vdot = float(2 * xi_dot @ Qxi)  # ξ̇ᵀQξ + ξᵀQξ̇ with Q symmetric
        else:
            Vdot = (V - state.V) / dt if dt > 0 else 0.0
        rho = self.rho_law.update(
            state.rho, xi_norm=float(np.linalg.norm(xi)), K_norm=self.K_norm, Vdot=Vdot, dt=dt
        )
        w = unit_vector_term(z, rho, self.epsilon)
        tau = inverse_dynamics_torque(self.model, q, dq, y_pd + w)
        return tau, RobustState(rho=rho, V=V, Vdot=Vdot, z=z, w=w, t=t)
