"""Active disturbance rejection control (ADRC): a linear extended state observer per joint, in
the bandwidth parametrisation (a baseline).

Each joint is taken as q̈_i = f_i + b₀ᵢ u_i, with f_i the *total disturbance* — the coupling to
the other joints, gravity, friction, the model error and external torques — and b₀ᵢ the
nominal input gain (by default 1 / B̂_ii at q = 0 of the controller's model; nothing else of the
model is used). The extended state observer (ESO) estimates z₁ ≈ q_i, z₂ ≈ q̇_i, z₃ ≈ f_i:

    ε = z₁ − q_i,  ż₁ = z₂ − β₁ ε,  ż₂ = z₃ − β₂ ε + b₀ u,  ż₃ = −β₃ ε,

with β₁ = 3ω_o, β₂ = 3ω_o², β₃ = ω_o³ (all three observer poles at −ω_o), and the control
cancels the estimate and closes a PD loop on the estimated state,

    u = (q̈_d + k_d (q̇_d − z₂) + k_p (q_d − z₁) − z₃) / b₀,  k_p = ω_c², k_d = 2 ω_c

(both closed-loop poles at −ω_c): Han, "From PID to active disturbance rejection control", IEEE
TIE 56(3), 2009; Gao, "Scaling and bandwidth-parameterization based controller tuning", ACC
2003. The usual rule of thumb is ω_o ≈ 3–10 ω_c. The observer reads q only; q̇ enters through
z₂.

In discrete time the ESO is advanced by explicit Euler over the time since the previous sample,
with the torque commanded there (held over the period), before the control is computed; it
starts at z₁ = q₀, z₂ = q̇₀, z₃ = 0. The law is straight arithmetic: its C is taped from this
text (codegen/laws/traced.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import PlantAcceleration, elapsed, positive_vector
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


def nominal_input_gain(model: Model) -> Array:
    """b₀ = 1 / diag(B̂(0)) [1/(kg·m²)] (1/kg for a prismatic joint): the default input gain."""
    return 1.0 / np.diag(np.asarray(model.mass_matrix(np.zeros(model.n)), dtype=float))


@dataclass(frozen=True)
class ADRCState:
    """The ESO's estimates z₁ ≈ q (n,) [rad], z₂ ≈ q̇ (n,) [rad/s], z₃ ≈ f (n,) [rad/s²]; the
    last torque (n,) [N·m] and time (not logged)."""

    z1: Array
    z2: Array
    z3: Array
    tau: Array = field(metadata={"log": False})
    t: float = field(default=float("nan"), metadata={"log": False})


@dataclass(frozen=True)
class ADRC:
    """model : the controller's model (its n); omega_c : (n,) controller bandwidths ω_c
    [rad/s]; omega_o : (n,) observer bandwidths ω_o [rad/s]; b0 : (n,) input gains
    [1/(kg·m²)] (:func:`nominal_input_gain` of the model by default)."""

    model: Model
    omega_c: Array
    omega_o: Array
    b0: Array | None = None
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        object.__setattr__(self, "omega_c", positive_vector("omega_c", self.omega_c, n))
        object.__setattr__(self, "omega_o", positive_vector("omega_o", self.omega_o, n))
        b0 = nominal_input_gain(self.model) if self.b0 is None else self.b0
        object.__setattr__(self, "b0", positive_vector("b0", b0, n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> ADRCState:
        zero = np.zeros(self.model.n)
        return ADRCState(z1=q0 + zero, z2=dq0 + zero, z3=zero, tau=zero)

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: ADRCState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, ADRCState]:
        w_o, w_c, b0 = self.omega_o, self.omega_c, np.asarray(self.b0)  # set by __post_init__
        dt = elapsed(t, state.t)
        eps = state.z1 - q
        z1 = state.z1 + dt * (state.z2 - (3.0 * w_o) * eps)
        z2 = state.z2 + dt * ((state.z3 - (3.0 * w_o * w_o) * eps) + b0 * state.tau)
        z3 = state.z3 - dt * ((w_o * w_o * w_o) * eps)
        u0 = ref.ddq + (2.0 * w_c) * (ref.dq - z2) + (w_c * w_c) * (ref.q - z1)
        tau = (u0 - z3) / b0
        return tau, ADRCState(z1=z1, z2=z2, z3=z3, tau=tau, t=t)
