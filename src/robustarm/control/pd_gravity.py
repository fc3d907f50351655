"""PD control with gravity compensation: u = K_P q̃ + K_D q̃̇ + ĝ(q) (a baseline)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.control.base import PlantAcceleration, as_gain_matrix
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@dataclass(frozen=True)
class PDGravityState:
    """PD with gravity compensation keeps no memory; its state records the compensation ĝ(q)."""

    g_hat: Array


@dataclass(frozen=True)
class PDGravity:
    """The simplest model-based baseline: no feedforward of the motion, only of gravity.

    model : the controller's model (for ĝ); Kp, Kd : (n,) diagonals or (n, n) gains.
    """

    model: Model
    Kp: Array
    Kd: Array

    def __post_init__(self) -> None:
        object.__setattr__(self, "Kp", as_gain_matrix("Kp", self.Kp, self.model.n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, self.model.n))

    @property
    def needs_plant_acceleration(self) -> bool:
        return False

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> PDGravityState:
        return PDGravityState(g_hat=np.asarray(self.model.gravity(q0)))

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: PDGravityState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, PDGravityState]:
        g_hat = np.asarray(self.model.gravity(q))
        tau = self.Kp @ (ref.q - q) + self.Kd @ (ref.dq - dq) + g_hat
        return tau, PDGravityState(g_hat=g_hat)
