"""The plant: the true arm the controller acts on. The state x = [q, q̇] exists only here."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.models.base import Array, Model, forward_dynamics


@dataclass(frozen=True)
class Plant:
    """The true model (its parameters and friction). Uncertainty = the controller's model differs.

    Later extensions (payload, disturbances, actuator limits) belong here, not in the model.
    """

    model: Model

    def __post_init__(self) -> None:
        # The model's own forward dynamics (a Pinocchio tree's ABA), looked up once.
        object.__setattr__(self, "_own_forward", getattr(self.model, "forward_dynamics", None))

    @property
    def n(self) -> int:
        return self.model.n

    def acceleration(self, q: Array, dq: Array, tau: Array) -> Array:
        """q̈ = B⁻¹(τ − C q̇ − F q̇ − g) of the true arm : (..., n).

        A model with a ``forward_dynamics(q, dq, tau)`` method of its own (a Pinocchio tree:
        the articulated-body algorithm, one O(n) pass) computes the same quantity by it.
        """
        own = self._own_forward  # type: ignore[attr-defined]
        if own is not None:
            return own(q, dq, tau)
        return forward_dynamics(self.model, q, dq, tau)

    def state_derivative(self, x: Array, tau: Array) -> Array:
        """ẋ = [q̇, q̈] for x = [q, q̇] : (..., 2n)."""
        n = x.shape[-1] // 2
        q, dq = x[..., :n], x[..., n:]
        return np.concatenate([dq, self.acceleration(q, dq, tau)], axis=-1)
