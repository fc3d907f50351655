"""The sampled-data closed loop: a digital controller, a zero-order hold and the plant.

At every sample t_k = k·T_s (computed from k, never accumulated) the controller reads q, q̇ and
the reference and returns a torque that is held until t_{k+1}; between samples the plant is
integrated by fixed-step RK4 with ``substeps`` steps per period.

Two engines run this loop. The *reference* engine below is plain Python over the model and
controller objects and runs anything that follows the protocols. The *compiled* engine
(:mod:`robustarm.fast`) runs the same kernels — the models' and laws' own arithmetic, compiled
by numba — for the closed-form models and the built-in controllers; ``engine="auto"`` (the
default) takes it whenever it can and gives the same Result to rounding.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast.engine import ENGINES, Engine, prepare
from robustarm.integrators import rk4_step
from robustarm.models.base import Array
from robustarm.plant import Plant
from robustarm.result import Result
from robustarm.trajectories import Reference, Trajectory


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
    engine: Engine = "auto",
) -> Result:
    """Run the closed loop from t = 0 to ``t_final`` [s].

    q0, dq0 : (n,) initial state (default zeros). A run whose state becomes non-finite or
    leaves ``max |x| <= divergence_bound`` stops and returns ``diverged = True`` with a message
    "diverged at t = ... s"; it never raises for that. ``progress(k, steps)`` is called every
    1000 samples. The trajectory is evaluated once, at all sample times (``trajectory(t)``
    with t of shape (T,)).

    engine : ``"auto"`` runs compiled when :func:`robustarm.fast.compiled_support` accepts the
    plant and controller (closed-form models; ComputedTorque, RobustInverseDynamics, PDPlus;
    numba installed) and the reference loop otherwise; ``"compiled"`` insists (ValueError if it
    cannot); ``"reference"`` always runs the Python loop.
    """
    steps = check_options(t_final, dt_control, substeps, divergence_bound)
    if engine not in ENGINES:
        raise ValueError(f"engine = {engine!r}: expected one of {ENGINES}")
    n = plant.n
    q = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float).copy()
    dq = np.zeros(n) if dq0 is None else np.asarray(dq0, dtype=float).copy()
    if q.shape != (n,) or dq.shape != (n,):
        raise ValueError(f"q0 and dq0 must each have {n} values")
    packed: Any = "the reference engine was asked for"
    if engine != "reference":
        packed = prepare(plant, controller)
    if engine == "compiled" and isinstance(packed, str):
        raise ValueError(f"engine='compiled' cannot run this: {packed}")
    if not isinstance(packed, str):
        from robustarm.fast.engine import simulate_compiled

        return simulate_compiled(
            plant, controller, trajectory, steps=steps, dt_control=dt_control,
            substeps=int(substeps), q=q, dq=dq, divergence_bound=divergence_bound,
            progress=progress, packed=packed,
        )  # fmt: skip
    return _simulate_reference(
        plant, controller, trajectory, steps=steps, dt_control=dt_control,
        substeps=int(substeps), q=q, dq=dq, divergence_bound=divergence_bound, progress=progress,
    )  # fmt: skip


def _simulate_reference(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    *,
    steps: int,
    dt_control: float,
    substeps: int,
    q: Array,
    dq: Array,
    divergence_bound: float,
    progress: Callable[[int, int], None] | None,
) -> Result:
    """The sampled-data loop in Python over the objects: runs every model and controller."""
    n = plant.n
    h = dt_control / substeps
    t_all = np.arange(steps + 1) * dt_control
    refs = trajectory(t_all)
    r_q, r_dq, r_ddq = (np.asarray(r, dtype=float) for r in refs)
    state = controller.init(q, dq, Reference(r_q[0], r_dq[0], r_ddq[0]))
    log_q, log_dq, log_tau = (
        np.empty((steps + 1, n)),
        np.empty((steps + 1, n)),
        np.empty((steps + 1, n)),
    )
    state_type: Any = type(state)
    fields = _logged_fields(state_type)
    signals: dict[str, list[Any]] = {key: [] for key in fields}
    needs_oracle = controller.needs_plant_acceleration
    diverged, message = False, ""
    stop = steps + 1
    with np.errstate(all="ignore"):  # a diverging run is reported, not warned about
        for k in range(steps + 1):
            t = k * dt_control
            ref = Reference(r_q[k], r_dq[k], r_ddq[k])
            # The privileged signal: the true plant's q̈ at this sample for a candidate torque.
            oracle = _acceleration_oracle(plant, q, dq) if needs_oracle else None
            tau, state = controller(t, q, dq, ref, state, plant_acceleration=oracle)
            log_q[k], log_dq[k], log_tau[k] = q, dq, tau
            for key in fields:
                signals[key].append(getattr(state, key))
            if not math.isfinite(log_tau[k].sum()) and not np.isfinite(log_tau[k]).all():
                diverged, message = True, f"diverged at t = {t:.4f} s: the torque is not finite"
                stop = k + 1
                break
            if k == steps:
                break
            tau_held = log_tau[k].copy()
            x = np.concatenate([q, dq])
            dynamics = _held_dynamics(plant, tau_held)
            for _ in range(substeps):
                x = rk4_step(dynamics, x, h)
            t_next = (k + 1) * dt_control
            largest = np.abs(x).max()  # NaN or inf when the state is not finite
            if not np.isfinite(largest):
                diverged, message = True, f"diverged at t = {t_next:.4f} s: the state is not finite"
                stop = k + 1
                break
            if largest > divergence_bound:
                diverged = True
                message = (
                    f"diverged at t = {t_next:.4f} s: |state| exceeded the bound "
                    f"{divergence_bound:g}"
                )
                stop = k + 1
                break
            q, dq = x[:n], x[n:]
            if progress is not None and (k + 1) % 1000 == 0:
                progress(k + 1, steps)
    return Result(
        t=t_all[:stop],
        q=log_q[:stop],
        dq=log_dq[:stop],
        q_ref=np.ascontiguousarray(r_q[:stop]),
        dq_ref=np.ascontiguousarray(r_dq[:stop]),
        ddq_ref=np.ascontiguousarray(r_ddq[:stop]),
        tau=log_tau[:stop],
        signals={key: np.asarray(value, dtype=float) for key, value in signals.items()},
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
        dt_control=dt_control,
        diverged=diverged,
        message=message,
    )


@functools.cache
def _logged_fields(state_type: Any) -> tuple[str, ...]:
    """The names :func:`~robustarm.control.base.logged_signals` records, per state type."""
    return tuple(f.name for f in dataclasses.fields(state_type) if f.metadata.get("log", True))
