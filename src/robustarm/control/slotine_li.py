"""Slotine–Li adaptive control with the model's regressor (a baseline).

s = q̃̇ + Λ q̃, q̇_r = q̇_d + Λ q̃, q̈_r = q̈_d + Λ q̃̇;
u = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D s,   π̂̇ = Γ Yᵀ s
(Slotine & Li, "On the adaptive control of robot manipulators", IJRR 6(3), 1987). It needs a
regressor of the split form Y(q, q̇, v, a) π = B(q) a + C(q, q̇) v + g(q); it is obtained from
the model's standard regressor Y(q, q̇, q̈) π = B q̈ + C(q, q̇) q̇ + g (eq. 2.68) by polarisation,
which is exact because the Christoffel symbols are symmetric (c_ijk = c_ikj, eq. 2.52), so
C(q, x) y = ½ [Γ(x + y) − Γ(x) − Γ(y)] with Γ(x) = C(q, x) x.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.control.base import PlantAcceleration, as_gain_matrix, elapsed, sliding_terms
from robustarm.trajectories import Reference
from robustarm.types import Array

Regressor = Callable[[Array, Array, Array], Array]


def split_regressor(regressor: Regressor, q: Array, dq: Array, v: Array, a: Array) -> Array:
    """Y(q, q̇, v, a) with Y π = B(q) a + C(q, q̇) v + g(q) : (n, p), from Y(q, q̇, q̈)."""
    zero = np.zeros_like(q)
    gravity = regressor(q, zero, zero)  # only g survives
    inertia = regressor(q, zero, a) - gravity  # B a
    # C(q, q̇) v by polarisation; each quadratic term also carries g, hence the correction.
    coriolis = 0.5 * (
        regressor(q, dq + v, zero) - regressor(q, dq, zero) - regressor(q, v, zero) + gravity
    )
    return inertia + coriolis + gravity


@dataclass(frozen=True)
class SlotineLiState:
    """The parameter estimate π̂ (p,) and the sliding variable s (n,)."""

    pi_hat: Array
    s: Array
    t: float = field(default=float("nan"), metadata={"log": False})


@dataclass(frozen=True)
class SlotineLi:
    """model : the controller's model, with ``regressor(q, dq, ddq)`` and ``parameter_vector()``
    (the initial estimate π̂(0)): the closed-form two-link (eq. 2.70–2.71), a Lagrangian chain,
    or a Pinocchio tree (Pinocchio's joint-torque regressor plus armature columns); Lambda :
    (n,) surface slopes [1/s]; Kd : (n,) or (n, n); Gamma : (p,) adaptation gains (a diagonal
    Γ). π̂ is integrated per sample (explicit Euler). torque_limit : (n,) the drives' limits
    [N·m] as the controller knows them (default none): while the torque it computes exceeds
    them, π̂ is held (anti-windup by conditional integration: K. J. Åström and T. Hägglund,
    *Advanced PID Control*, ISA, 2006, §3.5; for adaptive laws under input constraints,
    S. P. Karason and A. M. Annaswamy, IEEE Trans. Automatic Control 39(11), 1994).
    """

    model: Any
    Lambda: Array
    Kd: Array
    Gamma: Array
    torque_limit: tuple[float, ...] = ()
    needs_plant_acceleration: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        n = self.model.n
        if not callable(getattr(self.model, "regressor", None)):
            raise ValueError("Slotine–Li needs a model with a regressor Y(q, dq, ddq)")
        p = np.asarray(self.model.parameter_vector()).shape[-1]
        for name, size in (("Lambda", n), ("Gamma", p)):
            values = np.asarray(getattr(self, name), dtype=float)
            if values.shape != (size,) or not np.all(values > 0):
                raise ValueError(f"{name} = {values.tolist()}: expected {size} positive numbers")
            object.__setattr__(self, name, values)
        object.__setattr__(self, "Kd", as_gain_matrix("Kd", self.Kd, n))
        limit = tuple(float(x) for x in self.torque_limit)
        if limit and (len(limit) != n or not all(x > 0 for x in limit)):
            raise ValueError(
                f"torque_limit = {list(limit)}: expected {n} positive torques [N·m], or none"
            )
        object.__setattr__(self, "torque_limit", limit)

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> SlotineLiState:
        s = (ref0.dq - dq0) + self.Lambda * (ref0.q - q0)
        return SlotineLiState(pi_hat=np.asarray(self.model.parameter_vector(), dtype=float), s=s)

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: SlotineLiState,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, SlotineLiState]:
        s, dq_r, ddq_r = sliding_terms(self.Lambda, q, dq, ref)
        Y = split_regressor(self.model.regressor, q, dq, dq_r, ddq_r)
        dt = elapsed(t, state.t)
        pi_hat: Array = state.pi_hat + dt * self.Gamma * (Y.T @ s)
        tau: Array = Y @ pi_hat + self.Kd @ s
        if self.torque_limit and np.any(np.abs(tau) > self.torque_limit):
            # Anti-windup by conditional integration: while the drives saturate, the error
            # says nothing about π̂ (the torque asked for is not the torque applied), so π̂ is
            # held instead of winding up.
            pi_hat = state.pi_hat
            tau = Y @ pi_hat + self.Kd @ s
        return tau, SlotineLiState(pi_hat=pi_hat, s=s, t=t)
