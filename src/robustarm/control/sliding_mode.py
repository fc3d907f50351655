"""Classical sliding-mode control with a saturation boundary layer (Slotine; a baseline).

s = q̃̇ + Λ q̃ (zero on the sliding surface), q̇_r = q̇_d + Λ q̃, q̈_r = q̈_d + Λ q̃̇,
u = B̂(q) q̈_r + Ĉ(q, q̇) q̇_r + ĝ(q) + K_D s + k ⊙ sat(s / φ),
with sat the unit saturation applied per joint (Slotine & Li, *Applied Nonlinear Control*, 1991,
§7.2 and §9.3). The switching gain k must exceed the model error's effect; φ trades tracking
precision (the error stays within a layer of width about φ/λ) against chattering. Its C
(``export``, the compiled loop) is taped from this text (:mod:`robustarm.codegen.laws.traced`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    as_gain_matrix,
    positive_vector,
    sliding_terms,
)
from robustarm.kernels import clip
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@dataclass(frozen=True)
class SlidingModeState:
    """The sliding variable s = q̃̇ + Λ q̃ (n,), logged to show the surface being reached."""

    s: Array


@dataclass(frozen=True)
class SlidingMode:
    """model : the controller's model; Lambda : (n,) surface slopes λ_i [1/s]; Kd : (n,) or
    (n, n) gain on s; k : (n,) switching gains [N·m]; phi : (n,) boundary-layer widths [rad/s]."""

    model: Model
    Lambda: Array
    Kd: Array
    k: Array
    phi: Array
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        object.__setattr__(self, "Lambda", positive_vector("Lambda", self.Lambda, n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, n))
        object.__setattr__(self, "k", positive_vector("k", self.k, n))
        object.__setattr__(self, "phi", positive_vector("phi", self.phi, n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> SlidingModeState:
        return SlidingModeState(s=np.zeros(self.model.n))  # each step sets s before reading it

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: SlidingModeState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, SlidingModeState]:
        s, dq_r, ddq_r = sliding_terms(self.Lambda, q, dq, ref)
        m = self.model
        u_model = m.mass_matrix(q) @ ddq_r + m.coriolis(q, dq) @ dq_r + m.gravity(q)
        tau = u_model + self.Kd @ s + self.k * clip(s / self.phi, -1.0, 1.0)
        return tau, SlidingModeState(s=s)
