"""Robust inverse dynamics with a unit-vector term (§3.2, eq. 3.20–3.27, 3.34, 3.41).

u = B̂(q) y + n̂(q, q̇),  y = q̈_d + K_D q̃̇ + K_P q̃ + w,  ξ = [q̃; q̃̇],  z = Dᵀ Q ξ,
w = ρ z/‖z‖ (eq. 3.26), or ρ z/ε inside the boundary layer ‖z‖ < ε (eq. 3.41).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    as_gain_matrix,
    mass_and_bias_into,
    outer_loop_into,
    plant_acceleration_into,
    torque_into,
    tracking_error,
    tracking_error_into,
)
from robustarm.control.lyapunov import lyapunov_matrix
from robustarm.control.rho import RhoLaw, rho_update
from robustarm.kernels import (
    add_into,
    dot,
    fill_into,
    kernel,
    matvec_into,
    norm,
    scale_into,
    sub_into,
)
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array

VdotSource = Literal["plant_acceleration", "difference", "filtered_difference"]
VDOT_SOURCES: tuple[VdotSource, ...] = ("plant_acceleration", "difference", "filtered_difference")


@kernel
def unit_vector_into(z: Array, rho: float, epsilon: float, out: Array) -> None:
    """w of eq. 3.26 (ε = 0) or eq. 3.41 (ε > 0) into ``out`` (n,). w = 0 where z = 0."""
    z_norm = norm(z)
    if z_norm >= epsilon and z_norm > 0:
        scale_into(rho / z_norm, z, out)
    elif epsilon > 0:
        scale_into(rho / epsilon, z, out)
    else:
        fill_into(0.0, out)


def unit_vector_term(z: Array, rho: float, epsilon: float) -> Array:
    """w of eq. 3.26 (ε = 0) or eq. 3.41 (ε > 0) : (n,). w = 0 where z = 0."""
    z = np.asarray(z, dtype=float)
    out = np.empty(z.shape)
    unit_vector_into(z, float(rho), float(epsilon), out)
    return out


@kernel
def robust_law(
    model: Any,
    plant: Any,
    rho_law: Any,
    Q: Array,
    Kp: Array,
    Kd: Array,
    K_norm: float,
    epsilon: float,
    vdot_from_plant: bool,
    vdot_filter_time: float,
    t: float,
    t_prev: float,
    rho_prev: float,
    V_prev: float,
    Vdot_prev: float,
    q: Array,
    dq: Array,
    q_d: Array,
    dq_d: Array,
    ddq_d: Array,
    xi: Array,
    Qxi: Array,
    y_pd: Array,
    y: Array,
    w: Array,
    B: Array,
    nb: Array,
    tau: Array,
    ddq: Array,
    work: Any,
) -> tuple[float, float, float]:
    """One tick of the robust law; returns (ρ, V, V̇) and fills ξ = [q̃; q̃̇], Qξ (z = its last n
    entries), y_pd = q̈_d + K_D q̃̇ + K_P q̃, y = y_pd + w, w, the controller model's B̂ and n̂ at
    this sample and the torque τ = B̂ y + n̂.

    t_prev, rho_prev, V_prev, Vdot_prev : the previous sample's time (NaN at the first sample:
    no adaptation), ρ, V and V̇. ``plant`` is the privileged q̈ source (read only when
    ``vdot_from_plant``); ``ddq`` is scratch. Otherwise V̇ is the difference quotient
    (V_k − V_{k−1})/T_s, low-passed when vdot_filter_time τ_f > 0:
    V̇_k = a V̇_{k−1} + (1 − a)(V_k − V_{k−1})/T_s with a = exp(−T_s/τ_f) (τ_f = 0: unfiltered).
    Run by :class:`RobustInverseDynamics` and the compiled loop.
    """
    n = q.shape[0]
    e, de = xi[:n], xi[n:]
    tracking_error_into(q, dq, q_d, dq_d, e, de)
    matvec_into(Q, xi, Qxi)
    V = dot(xi, Qxi)
    z = Qxi[n:]  # z = Dᵀ Q ξ picks the last n rows
    outer_loop_into(Kp, Kd, ddq_d, e, de, y_pd)
    dt = t - t_prev if np.isfinite(t_prev) else 0.0
    mass_and_bias_into(model, q, dq, B, nb, work)
    if vdot_from_plant:
        # V̇ of eq. 3.23 at this sample, under the torque the current ρ gives: explicit Euler
        # of ρ̇ = K·[V̇ > 0] (using the torque held since the last sample instead would
        # lag one period and read the unit vector's switching as V̇ > 0).
        unit_vector_into(z, rho_prev, epsilon, w)
        add_into(y_pd, w, y)
        torque_into(B, nb, y, tau)
        plant_acceleration_into(plant, q, dq, tau, ddq, work)
        sub_into(ddq_d, ddq, ddq)  # the last n entries of ξ̇ = [q̃̇; q̈_d − q̈]
        Vdot = 2 * (dot(de, Qxi[:n]) + dot(ddq, z))  # ξ̇ᵀQξ + ξᵀQξ̇ with Q symmetric
    else:
        Vdot = (V - V_prev) / dt if dt > 0 else 0.0
        if vdot_filter_time > 0 and dt > 0:
            # The exact discretisation of τ_f V̇_f' + V̇_f = V̇ with V̇ held over the sample.
            a = np.exp(-dt / vdot_filter_time)
            Vdot = a * Vdot_prev + (1 - a) * Vdot
    rho = rho_update(rho_law, rho_prev, norm(xi), norm(z), K_norm, Vdot, dt)
    unit_vector_into(z, rho, epsilon, w)
    add_into(y_pd, w, y)
    torque_into(B, nb, y, tau)
    return rho, V, Vdot


@dataclass(frozen=True)
class RobustState:
    """ρ, the Lyapunov function V = ξᵀQξ (eq. 3.22), its rate V̇, z = DᵀQξ and w.

    V̇ is the one the ρ law saw: with ``"filtered_difference"`` the low-pass's output, which is
    also the filter's state for the next sample.
    """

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
    continuous-time simulation like the seed's has for free), ``"difference"``
    ((V_k − V_{k−1})/T_s, no acceleration sensor needed) or ``"filtered_difference"`` (that
    quotient through a first-order low-pass of time constant vdot_filter_time τ_f [s],
    V̇_f,k = a V̇_f,k−1 + (1 − a)(V_k − V_{k−1})/T_s, a = exp(−T_s/τ_f), starting from V̇_f = 0;
    it smooths measurement noise at the price of a lag ≈ τ_f). τ_f defaults to 5 ms: five
    samples at the seed's 1 kHz, a corner (200 rad/s) eight times above the fastest pole of the
    seed's PD error dynamics (≈ 25 rad/s for K_P = 68, K_D = 28), so the lag is small against
    the error's own time scale; it is read only by ``"filtered_difference"``.
    """

    model: Model
    Kp: Array
    Kd: Array
    rho_law: RhoLaw
    P: Array | None = None
    epsilon: float = 0.0
    vdot_source: VdotSource = "plant_acceleration"
    vdot_filter_time: float = 0.005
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
        if not 0 < self.vdot_filter_time < float("inf"):
            raise ValueError(
                f"vdot_filter_time = {self.vdot_filter_time!r}: expected a positive, finite time "
                "constant [s] (the low-pass of vdot_source 'filtered_difference')"
            )

    @property
    def needs_plant_acceleration(self) -> bool:
        return self.vdot_source == "plant_acceleration"

    @property
    def filter_time(self) -> float:
        """τ_f as :func:`robust_law` takes it: 0 (no filter) unless V̇ is a filtered difference."""
        return self.vdot_filter_time if self.vdot_source == "filtered_difference" else 0.0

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
        if self.vdot_source == "plant_acceleration" and plant_acceleration is None:
            raise ValueError("vdot_source 'plant_acceleration' needs plant_acceleration")
        xi, Qxi = np.empty(2 * n), np.empty(2 * n)
        y_pd, y, w, nb, tau, ddq = (np.empty(n) for _ in range(6))
        rho, V, Vdot = robust_law(
            self.model,
            plant_acceleration,
            self.rho_law,
            self.Q,
            self.Kp,
            self.Kd,
            self.K_norm,
            self.epsilon,
            self.vdot_source == "plant_acceleration",
            self.filter_time,
            float(t),
            state.t,
            state.rho,
            state.V,
            state.Vdot,
            np.asarray(q, dtype=float),
            np.asarray(dq, dtype=float),
            ref.q,
            ref.dq,
            ref.ddq,
            xi,
            Qxi,
            y_pd,
            y,
            w,
            np.empty((n, n)),
            nb,
            tau,
            ddq,
            None,
        )
        return tau, RobustState(rho=rho, V=V, Vdot=Vdot, z=Qxi[n:], w=w, t=t)
