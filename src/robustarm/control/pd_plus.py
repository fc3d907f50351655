"""The nonlinear PD+ controller of §3.3 (eq. 3.45–3.53).

u = u_ff + u_fb,  u_ff = B_n(q) q̈_d + C_n(q, q̇) q̇_d + g_n(q)  (eq. 3.46, on the nominal model),
u_fb = K_p(q̃) q̃ + K_d(q̃, q̃̇) q̃̇  (eq. 3.53).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.control.base import (
    PlantAcceleration,
    model_terms_into,
    tracking_error,
    tracking_error_into,
)
from robustarm.control.gains import (
    Gain,
    NonlinearDerivativeGain,
    NonlinearProportionalGain,
    gain_into,
)
from robustarm.kernels import add_into, kernel, matvec_add_into, matvec_into
from robustarm.models.base import Model
from robustarm.trajectories import Reference
from robustarm.types import Array


@kernel
def pd_plus_law(
    model: Any,
    Kp_gain: Any,
    Kd_gain: Any,
    q: Array,
    dq: Array,
    q_d: Array,
    dq_d: Array,
    ddq_d: Array,
    e: Array,
    de: Array,
    B: Array,
    C: Array,
    g: Array,
    Kp: Array,
    Kd: Array,
    tau: Array,
    work: Any,
) -> None:
    """One tick: u = B_n q̈_d + C_n q̇_d + g_n + K_p q̃ + K_d q̃̇ (eq. 3.46, 3.53) into ``tau``;
    also fills e, de, the nominal B, C, g and the gains Kp, Kd used. Run by :class:`PDPlus` and
    the compiled loop."""
    tracking_error_into(q, dq, q_d, dq_d, e, de)
    model_terms_into(model, q, dq, B, C, g, work)
    matvec_into(B, ddq_d, tau)
    matvec_add_into(C, dq_d, tau)
    add_into(tau, g, tau)
    gain_into(Kp_gain, e, de, Kp)
    gain_into(Kd_gain, e, de, Kd)
    matvec_add_into(Kp, e, tau)
    matvec_add_into(Kd, de, tau)


@dataclass(frozen=True)
class PDPlusState:
    """The gain matrices used at this sample, logged so their evolution can be plotted."""

    Kp: Array
    Kd: Array


@dataclass(frozen=True)
class PDPlus:
    """PD+ with gain objects; the seed's nonlinear gains (eq. 3.98–3.99) by default.

    model : the nominal model (B_n, C_n, g_n) — e.g. the arm with the nominal payload.
    With constant gains this is the linear PD+ law.
    """

    model: Model
    Kp: Gain = field(default_factory=NonlinearProportionalGain)
    Kd: Gain = field(default_factory=NonlinearDerivativeGain)

    def __post_init__(self) -> None:
        for name in ("Kp", "Kd"):
            gain = getattr(self, name)
            if gain.n != self.model.n:
                raise ValueError(f"{name} has {gain.n} joints: expected {self.model.n}")

    @property
    def needs_plant_acceleration(self) -> bool:
        return False

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> PDPlusState:
        e, de = tracking_error(q0, dq0, ref0)
        return PDPlusState(Kp=self.Kp(e, de), Kd=self.Kd(e, de))

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: PDPlusState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, PDPlusState]:
        n = self.model.n
        e, de, g, tau = (np.empty(n) for _ in range(4))
        B, C, Kp, Kd = (np.empty((n, n)) for _ in range(4))
        q, dq = np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        pd_plus_law(
            self.model, self.Kp, self.Kd, q, dq, ref.q, ref.dq, ref.ddq, e, de, B, C, g, Kp, Kd,
            tau, None,
        )  # fmt: skip
        return tau, PDPlusState(Kp=Kp, Kd=Kd)
