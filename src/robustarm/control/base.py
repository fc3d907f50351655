"""The controller interface and the inverse-dynamics arithmetic the laws share.

A controller has immutable gains and an explicit state::

    state = controller.init(q0, dq0, ref0)
    tau, state = controller(t, q, dq, ref, state, plant_acceleration=...)

Everything worth plotting (ρ, V, V̇, z, ...) is a field of the state, so the simulator logs it
without knowing the controller. ``plant_acceleration`` is a privileged signal: the true plant's
q̈ at the current sample as a function of the torque applied, ``tau -> ddq``. Only controllers
with ``needs_plant_acceleration = True`` receive it; no real controller could.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from robustarm.models.base import Array, Model, bias_forces
from robustarm.trajectories import Reference

PlantAcceleration = Callable[[Array], Array]


class Controller(Protocol):
    @property
    def needs_plant_acceleration(self) -> bool:
        """Whether the controller reads the privileged ``plant_acceleration`` signal."""
        ...

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> Any: ...

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: Any,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, Any]: ...


def logged_signals(state: Any) -> dict[str, Any]:
    """The fields of a controller state that the simulator records (all but ``log=False``)."""
    return {
        f.name: getattr(state, f.name)
        for f in dataclasses.fields(state)
        if f.metadata.get("log", True)
    }


def as_gain_matrix(name: str, gain: Array, n: int | None = None) -> Array:
    """A gain given as a diagonal (n,) or a full (n, n) matrix, as a symmetric PD (n, n) matrix."""
    K = np.asarray(gain, dtype=float)
    if K.ndim == 1:
        K = np.diag(K)
    if K.ndim != 2 or K.shape[0] != K.shape[1] or (n is not None and K.shape[0] != n):
        expected = f"{n} values or an {n}x{n} matrix" if n else "a list or a square matrix"
        raise ValueError(f"{name} has shape {np.shape(gain)}: expected {expected}")
    if not np.all(np.isfinite(K)) or not np.allclose(K, K.T):
        raise ValueError(f"{name} must be a finite symmetric matrix")
    if np.linalg.eigvalsh(K).min() <= 0:
        raise ValueError(f"{name} = {K.tolist()}: expected a positive definite gain")
    return K


def tracking_error(q: Array, dq: Array, ref: Reference) -> tuple[Array, Array]:
    """q̃ = q_d − q and its rate (§3.1, eq. 3.9)."""
    return ref.q - q, ref.dq - dq


def outer_loop(Kp: Array, Kd: Array, ref: Reference, e: Array, de: Array) -> Array:
    """y = q̈_d + K_D q̃̇ + K_P q̃ (eq. 3.8, 3.20 without w) : (n,)."""
    return ref.ddq + Kd @ de + Kp @ e


def inverse_dynamics_torque(model: Model, q: Array, dq: Array, y: Array) -> Array:
    """u = B̂(q) y + n̂(q, q̇) on the controller's own model (eq. 3.5, 3.11) : (n,)."""
    return model.mass_matrix(q) @ y + bias_forces(model, q, dq)
