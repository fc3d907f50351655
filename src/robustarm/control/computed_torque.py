"""Inverse dynamics (computed torque) control, eq. 3.5–3.8 and 3.11."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    as_gain_matrix,
    inverse_dynamics_into,
    outer_loop_into,
    tracking_error_into,
)
from robustarm.kernels import kernel
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@kernel
def computed_torque_law(
    model: Any,
    Kp: Array,
    Kd: Array,
    q: Array,
    dq: Array,
    q_d: Array,
    dq_d: Array,
    ddq_d: Array,
    e: Array,
    de: Array,
    y: Array,
    tau: Array,
    work: Any,
) -> None:
    """One tick of the law: e, de (eq. 3.9), y (eq. 3.8) and tau = B̂ y + n̂ (eq. 3.11), each (n,),
    written into the arrays of those names. Run by :class:`ComputedTorque` and the compiled loop.
    """
    tracking_error_into(q, dq, q_d, dq_d, e, de)
    outer_loop_into(Kp, Kd, ddq_d, e, de, y)
    inverse_dynamics_into(model, q, dq, y, tau, work)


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
        e, de, y, tau = np.empty((4, self.model.n))
        computed_torque_law(
            self.model, self.Kp, self.Kd, q, dq, ref.q, ref.dq, ref.ddq, e, de, y, tau, None
        )
        return tau, ComputedTorqueState(y=y)
