"""The plant: the true arm the controller acts on. The state x = [q, q̇] exists only here.

The plant is the true model (its parameters, payload and joint friction F_v q̇ + F_s sgn(q̇),
eq. 2.48) plus what acts on it from outside the controller: the actuators' torque and rate limits,
an external torque disturbance and a payload change (a grasp). Those three are off by default
(``None``); with them off the plant is exactly its model's forward dynamics.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.hardware.actuators import Actuators
from robustarm.hardware.disturbance import Disturbance
from robustarm.hardware.payload_change import PayloadChange
from robustarm.models.base import Model, forward_dynamics
from robustarm.types import Array


@dataclass(frozen=True)
class Plant:
    """The true arm. Uncertainty = the controller's model differs from :attr:`model`.

    model : the true model, friction and the payload carried from t = 0 included; actuators :
    the drives' limits, applied by the simulator to every torque before it reaches the plant
    (:meth:`limit`); disturbance : τ_d(t) added to the applied torque; payload_change : the model
    from a given time on. Each is off when ``None`` or when it sets nothing.
    """

    model: Model
    actuators: Actuators | None = None
    disturbance: Disturbance | None = None
    payload_change: PayloadChange | None = None
    # Another physics engine stepping the plant (models.tree.mujoco_engine.MujocoEngine), or
    # None: robustarm's own forward dynamics and RK4.
    engine: Any = None

    def __post_init__(self) -> None:
        # The model's own forward dynamics (a Pinocchio tree's ABA), looked up once.
        object.__setattr__(self, "_own_forward", getattr(self.model, "forward_dynamics", None))
        n = self.model.n
        for part in (self.actuators, self.disturbance):
            if part is not None:
                part.check_size(n)
        # Inactive parts are dropped here, so that an all-off plant computes exactly as a bare one.
        actuators, disturbance = self.actuators, self.disturbance
        active = {
            "actuators": actuators if actuators is not None and actuators.active else None,
            "disturbance": disturbance if disturbance is not None and disturbance.active else None,
        }
        object.__setattr__(self, "_active", active)
        change = self.payload_change
        segments = None
        if change is not None:
            if change.model.n != n:
                raise ValueError(f"payload_change.model has {change.model.n} joints, the plant {n}")
            # The plant before and after the change, each without a pending change.
            before = dataclasses.replace(self, payload_change=None)
            segments = (before, dataclasses.replace(before, model=change.model))
        object.__setattr__(self, "_segments", segments)

    @property
    def conditions(self) -> tuple[str, ...]:
        """The active non-ideal parts, in words (empty for a bare model)."""
        out = []
        actuators, disturbance = self._active["actuators"], self._active["disturbance"]  # type: ignore[attr-defined]
        if actuators is not None:
            kinds = [
                name
                for name, values in (
                    ("torque", actuators.torque_limit),
                    ("rate", actuators.rate_limit),
                )
                if values
            ]
            out.append(f"actuator {' and '.join(kinds)} limits")
        if disturbance is not None:
            out.append("a torque disturbance")
        if self.payload_change is not None:
            out.append(f"a payload change at t = {self.payload_change.time:g} s")
        if self.engine is not None:
            out.append("a MuJoCo plant")
        return tuple(out)

    def at(self, t: float) -> Plant:
        """The plant in force over a control period starting at ``t`` [s]: without a pending
        payload change, its model switched where ``t >= payload_change.time``."""
        segments = self._segments  # type: ignore[attr-defined]
        if segments is None:
            return self
        assert self.payload_change is not None
        return segments[1] if t >= self.payload_change.time else segments[0]

    def limit(self, command: Array, previous: Array, dt: float) -> Array:
        """The torque the actuators apply (n,) for ``command`` after ``previous`` (n,) held over
        the last period of ``dt`` [s]; ``command`` itself when there are no limits."""
        actuators = self._active["actuators"]  # type: ignore[attr-defined]
        return command if actuators is None else actuators.apply(command, previous, dt)

    def disturbance_at(self, t: float) -> Array | None:
        """τ_d(t) : (n,) [N·m], or None without a disturbance."""
        disturbance = self._active["disturbance"]  # type: ignore[attr-defined]
        return None if disturbance is None else disturbance(t)

    @property
    def n(self) -> int:
        return self.model.n

    def acceleration(self, q: Array, dq: Array, tau: Array, *, t: float = 0.0) -> Array:
        """q̈ = B⁻¹(τ + τ_d(t) − C q̇ − F q̇ − g) of the true arm at time t [s] : (..., n).

        ``tau`` is the applied torque (after the actuators' limits); t selects the disturbance
        and, with a payload change, the model (see :meth:`at`). A model with a
        ``forward_dynamics(q, dq, tau)`` method of its own (a Pinocchio tree: the
        articulated-body algorithm, one O(n) pass) computes the same quantity by it.
        """
        if self._segments is not None:  # type: ignore[attr-defined]
            return self.at(t).acceleration(q, dq, tau, t=t)
        disturbance = self.disturbance_at(t)
        if disturbance is not None:
            tau = tau + disturbance
        if self.engine is not None:
            return self.engine.acceleration(q, dq, tau)
        own = self._own_forward  # type: ignore[attr-defined]
        if own is not None:
            return own(q, dq, tau)
        return forward_dynamics(self.model, q, dq, tau)

    def state_derivative(self, x: Array, tau: Array, *, t: float = 0.0) -> Array:
        """ẋ = [q̇, q̈] for x = [q, q̇] : (..., 2n) at time t [s]."""
        n = x.shape[-1] // 2
        q, dq = x[..., :n], x[..., n:]
        return np.concatenate([dq, self.acceleration(q, dq, tau, t=t)], axis=-1)
