"""The nonlinear PD+ controller of §3.3 (eq. 3.45–3.53).

u = u_ff + u_fb,  u_ff = B_n(q) q̈_d + C_n(q, q̇) q̇_d + g_n(q)  (eq. 3.46, on the nominal model),
u_fb = K_p(q̃) q̃ + K_d(q̃, q̃̇) q̃̇  (eq. 3.53).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robustarm.control.base import PlantAcceleration, tracking_error
from robustarm.control.gains import Gain, NonlinearDerivativeGain, NonlinearProportionalGain
from robustarm.models.base import Array, Model
from robustarm.trajectories import Reference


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
        e, de = tracking_error(q, dq, ref)
        m = self.model
        u_ff = m.mass_matrix(q) @ ref.ddq + m.coriolis(q, dq) @ ref.dq + m.gravity(q)
        Kp, Kd = self.Kp(e, de), self.Kd(e, de)
        return u_ff + Kp @ e + Kd @ de, PDPlusState(Kp=Kp, Kd=Kd)
