"""Inverse dynamics (computed torque) control, eq. 3.5–3.8 and 3.11."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    as_gain_matrix,
    inverse_dynamics_torque,
    outer_loop,
    tracking_error,
)
from robustarm.models.base import Array, Model
from robustarm.trajectories import Reference


@dataclass(frozen=True)
class ComputedTorqueState:
    """The computed-torque law keeps no memory; its state records the outer-loop input y."""

    y: Array


@dataclass(frozen=True)
class ComputedTorque:
    """u = B̂(q) y + n̂(q, q̇), y = q̈_d + K_D q̃̇ + K_P q̃.

    model : the controller's model (B̂, n̂), a different instance from the plant's when the
    model is uncertain. Kp, Kd : (n,) diagonals or (n, n) positive definite gains.
    With B̂ = B and n̂ = n the error obeys q̃̈ + K_D q̃̇ + K_P q̃ = 0 (eq. 3.9).
    """

    model: Model
    Kp: Array
    Kd: Array
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "Kp", as_gain_matrix("Kp", self.Kp, self.model.n))
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, self.model.n))

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> ComputedTorqueState:
        return ComputedTorqueState(y=np.zeros(self.model.n))

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: ComputedTorqueState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, ComputedTorqueState]:
        e, de = tracking_error(q, dq, ref)
        y = outer_loop(self.Kp, self.Kd, ref, e, de)
        return inverse_dynamics_torque(self.model, q, dq, y), ComputedTorqueState(y=y)
