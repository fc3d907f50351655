"""The sampled-data closed loop: a digital controller, a zero-order hold and the plant.

At every sample t_k = k·T_s (computed from k, never accumulated) the controller reads q, q̇ and
the reference and returns a torque that is held until t_{k+1}; between samples the plant is
integrated by fixed-step RK4 with ``substeps`` steps per period.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from robustarm.control.base import Controller, logged_signals
from robustarm.integrators import rk4_step
from robustarm.models.base import Array
from robustarm.plant import Plant
from robustarm.result import Result
from robustarm.trajectories import Trajectory


def check_options(t_final: float, dt_control: float, substeps: int, bound: float) -> int:
    if not (np.isfinite(dt_control) and dt_control > 0):
        raise ValueError(f"dt_control = {dt_control!r}: expected a positive sample period [s]")
    if not (np.isfinite(t_final) and t_final > 0):
        raise ValueError(f"t_final = {t_final!r}: expected a positive duration [s]")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps = {substeps!r}: expected an integer >= 1")
    if not bound > 0:
        raise ValueError(f"divergence_bound = {bound!r}: expected a positive number")
    steps = round(t_final / dt_control)
    if steps < 1 or abs(steps * dt_control - t_final) > 1e-9 * max(1.0, t_final):
        raise ValueError(
            f"t_final = {t_final!r} is not a whole number of sample periods dt_control = "
            f"{dt_control!r}"
        )
    return int(steps)


def _acceleration_oracle(plant: Plant, q: Array, dq: Array) -> Callable[[Array], Array]:
    """τ ↦ the true plant's q̈ at the state (q, q̇): the privileged signal for V̇."""
    return lambda tau: plant.acceleration(q, dq, tau)


def _held_dynamics(plant: Plant, tau: Array) -> Callable[[Array], Array]:
    """x ↦ ẋ with the torque held (zero-order hold)."""
    return lambda x: plant.state_derivative(x, tau)


def simulate(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    *,
    t_final: float,
    dt_control: float = 1e-3,
    substeps: int = 1,
    q0: Array | None = None,
    dq0: Array | None = None,
    divergence_bound: float = 1e6,
    progress: Callable[[int, int], None] | None = None,
) -> Result:
    """Run the closed loop from t = 0 to ``t_final`` [s].

    q0, dq0 : (n,) initial state (default zeros). A run whose state becomes non-finite or
    leaves ``max |x| <= divergence_bound`` stops and returns ``diverged = True`` with a message
    "diverged at t = ... s"; it never raises for that. ``progress(k, steps)`` is called every
    1000 samples.
    """
    steps = check_options(t_final, dt_control, substeps, divergence_bound)
    n = plant.n
    q = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float).copy()
    dq = np.zeros(n) if dq0 is None else np.asarray(dq0, dtype=float).copy()
    if q.shape != (n,) or dq.shape != (n,):
        raise ValueError(f"q0 and dq0 must each have {n} values")
    h = dt_control / substeps
    state = controller.init(q, dq, trajectory(0.0))
    rows: dict[str, list[Any]] = {
        key: [] for key in ("t", "q", "dq", "q_ref", "dq_ref", "ddq_ref", "tau")
    }
    signals: dict[str, list[Any]] = {}
    diverged, message = False, ""
    with np.errstate(all="ignore"):  # a diverging run is reported, not warned about
        for k in range(steps + 1):
            t = k * dt_control
            ref = trajectory(t)
            # The privileged signal: the true plant's q̈ at this sample for a candidate torque.
            oracle = (
                _acceleration_oracle(plant, q, dq) if controller.needs_plant_acceleration else None
            )
            tau, state = controller(t, q, dq, ref, state, plant_acceleration=oracle)
            for key, value in (
                ("t", t),
                ("q", q),
                ("dq", dq),
                ("q_ref", ref.q),
                ("dq_ref", ref.dq),
                ("ddq_ref", ref.ddq),
                ("tau", tau),
            ):
                rows[key].append(value)
            for key, value in logged_signals(state).items():
                signals.setdefault(key, []).append(value)
            if not np.all(np.isfinite(tau)):
                diverged, message = True, f"diverged at t = {t:.4f} s: the torque is not finite"
                break
            if k == steps:
                break
            tau_held = np.asarray(tau, dtype=float)
            x = np.concatenate([q, dq])
            dynamics = _held_dynamics(plant, tau_held)
            for _ in range(substeps):
                x = rk4_step(dynamics, x, h)
            t_next = (k + 1) * dt_control
            if not np.all(np.isfinite(x)):
                diverged, message = True, f"diverged at t = {t_next:.4f} s: the state is not finite"
                break
            if np.abs(x).max() > divergence_bound:
                diverged = True
                message = (
                    f"diverged at t = {t_next:.4f} s: |state| exceeded the bound "
                    f"{divergence_bound:g}"
                )
                break
            q, dq = x[:n], x[n:]
            if progress is not None and (k + 1) % 1000 == 0:
                progress(k + 1, steps)
    arrays = {key: np.asarray(value, dtype=float) for key, value in rows.items()}
    return Result(
        **arrays,
        signals={key: np.asarray(value, dtype=float) for key, value in signals.items()},
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
        dt_control=dt_control,
        diverged=diverged,
        message=message,
    )
