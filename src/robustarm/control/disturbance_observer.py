"""Computed torque with a momentum-based disturbance observer (a baseline).

The model error is lumped into one torque τ_δ, so that the controller's model holds exactly:
B̂(q) q̈ + Ĉ(q, q̇) q̇ + F̂(q̇) + ĝ(q) = τ + τ_δ (τ_δ = (B̂ − B) q̈ + n̂ − n + τ_d). With the
generalised momentum p = B̂(q) q̇ and ṗ = τ + Ĉᵀ(q, q̇) q̇ − F̂(q̇) − ĝ(q) + τ_δ (the Christoffel
form's Ḃ̂ = Ĉ + Ĉᵀ), the residual

    r(t) = K_O [ p(t) − p(0) − ∫₀ᵗ (τ + Ĉᵀ q̇ − F̂ − ĝ + r) ds ]

obeys ṙ = K_O (τ_δ − r): a first-order filter of τ_δ with bandwidth K_O, from q and q̇ only — no
acceleration is measured (De Luca & Mattone, "Sensorless robot collision detection and hybrid
force/motion control", ICRA 2005; Haddadin, De Luca & Albu-Schäffer, "Robot collisions: a
survey on detection, isolation, and identification", IEEE T-RO 33(6), 2017, §IV). The estimate
is fed back into computed torque (eq. 3.5–3.11),

    u = B̂(q) (q̈_d + K_D q̃̇ + K_P q̃) + n̂(q, q̇) − r,

so that q̈ = y + B̂⁻¹ (τ_δ − r): where τ_δ is constant, the error system is the nominal one once r
has converged.

In discrete time the integral is summed per sample over the time since the previous one: the
torque the law commanded there exactly (the drives hold it over the period), the model's part
h = Ĉᵀ q̇ − F̂ − ĝ by the trapezoid rule (a rectangle left a bias of 1e-4 of the torque in r with
an exact model on the seed's reference), r as it was,
I_k = I_{k−1} + (t_k − t_{k−1}) (τ_{k−1} + (h_k + h_{k−1}) / 2 + r_{k−1}),
r_k = K_O (p_k − p_0 − I_k).
The law is straight arithmetic: its C is taped from this text (codegen/laws/traced.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import PlantAcceleration, as_gain_matrix, elapsed, positive_vector
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@dataclass(frozen=True)
class DisturbanceObserverState:
    """r (n,) [N·m] the disturbance estimate; the momentum p_0 = B̂(q_0) q̇_0 and the integral
    I (n,) [N·m·s] of the residual's definition; the last torque τ and model part h (n,)
    [N·m]; the last time."""

    r: Array
    p0: Array = field(metadata={"log": False})
    integral: Array = field(metadata={"log": False})
    tau: Array = field(metadata={"log": False})
    h: Array = field(metadata={"log": False})
    t: float = field(default=float("nan"), metadata={"log": False})


@dataclass(frozen=True)
class DisturbanceObserver:
    """model : the controller's model; Kp, Kd : (n,) diagonals or (n, n) gains of the outer loop
    (eq. 3.8); K_O : (n,) observer bandwidths [1/s] (r's time constant is 1/K_O)."""

    model: Model
    Kp: Array
    Kd: Array
    K_O: Array
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        object.__setattr__(self, "Kp", as_gain_matrix("Kp", self.Kp, n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, n))
        object.__setattr__(self, "K_O", positive_vector("K_O", self.K_O, n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> DisturbanceObserverState:
        n = self.model.n
        zero = np.zeros(n)
        return DisturbanceObserverState(
            r=zero, p0=self.model.mass_matrix(q0) @ dq0, integral=zero, tau=zero, h=zero
        )

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: DisturbanceObserverState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, DisturbanceObserverState]:
        m = self.model
        B, C, g, f = m.mass_matrix(q), m.coriolis(q, dq), m.gravity(q), m.friction(dq)
        dt = elapsed(t, state.t)
        h = C.T @ dq - f - g  # ṗ = τ + h + τ_δ
        integral = state.integral + dt * ((state.tau + 0.5 * (h + state.h)) + state.r)
        r = self.K_O * (B @ dq - state.p0 - integral)
        e, de = ref.q - q, ref.dq - dq
        y = ref.ddq + self.Kd @ de + self.Kp @ e
        tau = B @ y + (C @ dq + f + g) - r
        return tau, DisturbanceObserverState(r, state.p0, integral, tau, h, t)
