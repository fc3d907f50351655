"""Super-twisting sliding-mode control: a continuous second-order sliding mode (a baseline).

On the sliding variable of the sliding-mode baseline, s = q̃̇ + Λ q̃, with the model-based
equivalent control and q̇_r = q̇_d + Λ q̃, q̈_r = q̈_d + Λ q̃̇,

    u = B̂(q) q̈_r + Ĉ(q, q̇) q̇_r + ĝ(q) + k₁ ⊙ |s|^½ sgn(s) + v,    v̇ = k₂ ⊙ sgn(s),

per joint (Levant, "Sliding order and sliding accuracy in sliding mode control", Int. J.
Control 58(6), 1993; Moreno & Osorio, "Strict Lyapunov functions for the super-twisting
algorithm", IEEE TAC 57(4), 2012). The discontinuity sits under the integral, so u is a
continuous function of s and of time — no boundary layer is needed to avoid chattering, and s
and ṡ reach zero in finite time when the model error's rate is bounded, ‖d/dt Δ‖ ≤ L per joint
in the s-dynamics, with k₂ > L and k₁ large enough (Moreno & Osorio's sufficient condition; the
classical choice k₁ = 1.5 √L, k₂ = 1.1 L in the units of B⁻¹-scaled s).

In discrete time v is summed per sample with the time since the previous one,
v_k = v_{k−1} + (t_k − t_{k−1}) k₂ ⊙ sgn(s_k) (v_0 = 0), as :mod:`~robustarm.control.pid` sums
its integral. The law is straight arithmetic: its C (``export``, the compiled loop) is taped
from this text (:mod:`robustarm.codegen.laws.traced`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import PlantAcceleration, elapsed, positive_vector, sliding_terms
from robustarm.kernels import sign
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@dataclass(frozen=True)
class SuperTwistingState:
    """s = q̃̇ + Λ q̃ (n,) [rad/s] at the last sample, the integral term v (n,) [N·m], and the
    time of the last sample (not logged)."""

    s: Array
    v: Array
    t: float = field(default=float("nan"), metadata={"log": False})


@dataclass(frozen=True)
class SuperTwisting:
    """model : the controller's model; Lambda : (n,) surface slopes λ_i [1/s]; k1 : (n,) gains
    on |s|^½ sgn(s) [N·m·(s/rad)^½]; k2 : (n,) gains of v̇ = k₂ sgn(s) [N·m/s]."""

    model: Model
    Lambda: Array
    k1: Array
    k2: Array
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        for name in ("Lambda", "k1", "k2"):
            object.__setattr__(self, name, positive_vector(name, getattr(self, name), n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> SuperTwistingState:
        n = self.model.n
        return SuperTwistingState(s=np.zeros(n), v=np.zeros(n))

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: SuperTwistingState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, SuperTwistingState]:
        s, dq_r, ddq_r = sliding_terms(self.Lambda, q, dq, ref)
        dt = elapsed(t, state.t)
        sgn = sign(s)
        v = state.v + (dt * self.k2) * sgn
        m = self.model
        u_model = m.mass_matrix(q) @ ddq_r + m.coriolis(q, dq) @ dq_r + m.gravity(q)
        tau = u_model + (self.k1 * np.sqrt(np.abs(s))) * sgn + v
        return tau, SuperTwistingState(s=s, v=v, t=t)
