"""PID control with gravity compensation: u = K_P q̃ + K_I ∫q̃ dt + K_D q̃̇ + ĝ(q) (a baseline).

The integral is the controller's state, summed per sample with the time since the previous one,
z_k = z_{k−1} + (t_k − t_{k−1}) q̃_k (z_0 = 0, so the first torque is the PD-gravity one): a
real digital PID's running sum, replayable from any logged state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import PlantAcceleration, as_gain_matrix, elapsed
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


def _integral_gain(gain: Array, n: int) -> Array:
    """K_I as an (n, n) symmetric positive semidefinite matrix (zero switches the integral off)."""
    K = np.asarray(gain, dtype=float)
    if K.ndim == 1 and K.shape == (n,):
        K = np.diag(K)
    if K.shape != (n, n) or not np.all(np.isfinite(K)) or not np.allclose(K, K.T):
        raise ValueError(f"Ki = {np.asarray(gain).tolist()}: expected {n} values or an {n}x{n} "
                         "finite symmetric matrix")  # fmt: skip
    if np.linalg.eigvalsh(K).min() < 0:
        raise ValueError(f"Ki = {K.tolist()}: expected a positive semidefinite gain")
    return K


@dataclass(frozen=True)
class PIDGravityState:
    """z = ∫q̃ dt (n,) [rad·s] up to the last sample, the time of that sample (not logged)."""

    integral: Array
    t: float = field(default=float("nan"), metadata={"log": False})


@dataclass(frozen=True)
class PIDGravity:
    """PD with gravity compensation plus an integral of the error, which removes the steady
    offset a wrong ĝ leaves under PD (at rest q̃ → 0 needs K_I z = g(q_d) − ĝ(q_d)).

    model : the controller's model (for ĝ); Kp, Kd : (n,) diagonals or (n, n) positive definite
    gains; Ki : (n,) or (n, n) positive semidefinite.
    """

    model: Model
    Kp: Array
    Ki: Array
    Kd: Array
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        object.__setattr__(self, "Kp", as_gain_matrix("Kp", self.Kp, n))
        object.__setattr__(self, "Ki", _integral_gain(self.Ki, n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> PIDGravityState:
        return PIDGravityState(integral=np.zeros(self.model.n))

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: PIDGravityState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, PIDGravityState]:
        e, de = ref.q - q, ref.dq - dq
        dt = elapsed(t, state.t)
        integral: Array = state.integral + dt * e
        g_hat = np.asarray(self.model.gravity(q))
        tau: Array = self.Kp @ e + self.Ki @ integral + self.Kd @ de + g_hat
        return tau, PIDGravityState(integral=integral, t=t)
