"""The sampled-data closed loop: a digital controller, a zero-order hold and the plant.

At every sample t_k = k·T_s (computed from k, never accumulated) the controller reads q, q̇ and
the reference and returns a torque that is held until t_{k+1}; between samples the plant is
integrated by fixed-step RK4 with ``substeps`` steps per period.

Two engines run this loop. The *reference* engine below is plain Python over the model and
controller objects and runs anything that follows the protocols. The *compiled* engine
(:mod:`robustarm.fast`) runs the same kernels — the models' and laws' own arithmetic, compiled
by numba — for the closed-form models and the built-in controllers; ``engine="auto"`` (the
default) takes it whenever it can and gives the same Result to rounding.

Real-hardware conditions (docs/conditions.md) run in the reference loop only: sensors (noise,
quantization, differenced velocity), a one-sample computation delay, and the plant's actuator
limits, disturbance and payload change. Within one sample they act in the order
measure → controller → delay → rate limit → torque limit → plant + disturbance.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast.packing import ENGINES, Engine, prepare
from robustarm.hardware.sensors import Sensors
from robustarm.integrators import rk4_step_timed
from robustarm.options import check_options
from robustarm.plant import Plant
from robustarm.result import Result
from robustarm.trajectories import Reference, Trajectory
from robustarm.types import Array

DELAYS = (0, 1)
# The series the loop itself adds to Result.signals when a condition is on (beside the
# controller's own): the measured state, the command before the delay and the limits, which
# joints the limits changed, and the disturbance at each sample.
CONDITION_SIGNALS = ("q_measured", "dq_measured", "tau_command", "saturated", "tau_disturbance")


def _acceleration_oracle(
    plant: Plant, t: float, q: Array, dq: Array, applied: Callable[[Array], Array]
) -> Callable[[Array], Array]:
    """τ ↦ the true plant's q̈ at the state (q, q̇) at t: the privileged signal for V̇.

    ``applied`` maps the controller's candidate torque to what the plant will really get over
    the coming period (the actuators' limits; with a delay, the earlier command instead), and
    the plant adds its disturbance at t, so V̇ is the true one.
    """
    return lambda tau: plant.acceleration(q, dq, applied(tau), t=t)


def _held_dynamics(plant: Plant, tau: Array) -> Callable[[float, Array], Array]:
    """(t, x) ↦ ẋ with the torque held (zero-order hold)."""
    return lambda t, x: plant.state_derivative(x, tau, t=t)


def _checked_sensors(sensors: Sensors | None, n: int) -> Sensors | None:
    """The sensors, or None when they would read the true state anyway."""
    if sensors is None:
        return None
    if not isinstance(sensors, Sensors):
        raise TypeError(f"sensors = {sensors!r}: expected a robustarm.hardware.Sensors")
    sensors.check_size(n)
    return sensors if sensors.active else None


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
    sensors: Sensors | None = None,
    delay_samples: int = 0,
) -> Result:
    """Run the closed loop from t = 0 to ``t_final`` [s].

    q0, dq0 : (n,) initial state (default zeros). A run whose state becomes non-finite or
    leaves ``max |x| <= divergence_bound`` stops and returns ``diverged = True`` with a message
    "diverged at t = ... s"; it never raises for that. ``progress(k, steps)`` is called every
    1000 samples. The trajectory is evaluated once, at all sample times (``trajectory(t)``
    with t of shape (T,)).

    engine : ``"auto"`` runs compiled when :func:`robustarm.fast.compiled_support` accepts the
    plant and controller (closed-form models and Pinocchio trees of revolute and prismatic
    joints; ComputedTorque, RobustInverseDynamics, PDPlus; numba installed) and the reference
    loop otherwise; ``"compiled"`` insists (ValueError if it
    cannot); ``"reference"`` always runs the Python loop.

    sensors : what the controller reads instead of the true q, q̇ (default: the true state);
    delay_samples : 0, or 1 for a controller that runs one sample late (the torque computed at
    t_k is applied over [t_{k+1}, t_{k+2}); zero torque over the first period). Both, and the
    plant's actuator limits, disturbance and payload change, run in the reference loop only:
    ``"auto"`` takes it and ``"compiled"`` raises. ``Result.q, dq`` stay the true state and
    ``Result.tau`` the applied torque; the loop adds ``q_measured``/``dq_measured`` (sensors),
    ``tau_command`` (the controller's output; with a delay or actuator limits), ``saturated``
    (1.0 where the limits changed the torque reaching the drive, per joint) and
    ``tau_disturbance`` (τ_d(t_k)) to ``Result.signals``.
    """
    steps = check_options(t_final, dt_control, substeps, divergence_bound)
    if engine not in ENGINES:
        raise ValueError(f"engine = {engine!r}: expected one of {ENGINES}")
    if isinstance(delay_samples, bool) or delay_samples not in DELAYS:
        raise ValueError(f"delay_samples = {delay_samples!r}: expected one of {DELAYS}")
    n = plant.n
    sensors = _checked_sensors(sensors, n)
    q = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float).copy()
    dq = np.zeros(n) if dq0 is None else np.asarray(dq0, dtype=float).copy()
    if q.shape != (n,) or dq.shape != (n,):
        raise ValueError(f"q0 and dq0 must each have {n} values")
    packed: Any = "the reference engine was asked for"
    if sensors is not None or delay_samples:
        packed = "sensors and the computation delay run in the reference loop"
    elif engine != "reference":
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
        sensors=sensors, delay_samples=int(delay_samples),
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
    sensors: Sensors | None = None,
    delay_samples: int = 0,
) -> Result:
    """The sampled-data loop in Python over the objects: runs every model and controller.

    One sample k: the sensors read the true (q, q̇) → the controller computes the command u_k →
    the delay passes u_k (or, one sample late, u_{k−1}; 0 at k = 0) to the drives → rate limit →
    torque limit give the applied τ_k → the plant, with its disturbance, is integrated over
    [t_k, t_{k+1}) under τ_k held, with the model in force at t_k.
    """
    n = plant.n
    h = dt_control / substeps
    t_all = np.arange(steps + 1) * dt_control
    refs = trajectory(t_all)
    r_q, r_dq, r_ddq = (np.asarray(r, dtype=float) for r in refs)
    sensor_state = None if sensors is None else sensors.init()
    q_read, dq_read = q, dq
    if sensors is not None and sensor_state is not None:
        q_read, dq_read, sensor_state = sensors.measure(q, dq, dt_control, sensor_state)
    # The controller starts from what it reads, as a real one would.
    state = controller.init(q_read, dq_read, Reference(r_q[0], r_dq[0], r_ddq[0]))
    log_q, log_dq, log_tau = (
        np.empty((steps + 1, n)),
        np.empty((steps + 1, n)),
        np.empty((steps + 1, n)),
    )
    state_type: Any = type(state)
    fields = _logged_fields(state_type)
    signals: dict[str, list[Any]] = {key: [] for key in fields}
    limited = plant.actuators is not None and plant.actuators.active
    disturbed = plant.disturbance is not None and plant.disturbance.active
    wanted = {
        "q_measured": sensors is not None,
        "dq_measured": sensors is not None,
        "tau_command": limited or delay_samples > 0,
        "saturated": limited,
        "tau_disturbance": disturbed,
    }
    extra: dict[str, list[Any]] = {key: [] for key in CONDITION_SIGNALS if wanted[key]}
    clash = sorted(set(extra) & set(fields))
    if clash:
        raise ValueError(f"the controller's signals {clash} clash with the loop's own")
    needs_oracle = controller.needs_plant_acceleration
    # The drive's torque before t_0, and the command waiting in the delay line: none yet.
    previous: Array = np.zeros(n)
    pending: Array = np.zeros(n)
    diverged, message = False, ""
    stop = steps + 1
    with np.errstate(all="ignore"):  # a diverging run is reported, not warned about
        for k in range(steps + 1):
            t = k * dt_control
            ref = Reference(r_q[k], r_dq[k], r_ddq[k])
            segment = plant.at(t)  # the model in force over [t_k, t_{k+1})
            if sensors is None or sensor_state is None:
                q_read, dq_read = q, dq
            elif k > 0:  # the first reading was taken for the controller's init
                q_read, dq_read, sensor_state = sensors.measure(q, dq, dt_control, sensor_state)
            if delay_samples:
                # The drives get last sample's command: known before this one's is computed.
                delayed = plant.limit(pending, previous, dt_control)
                applied = _constant(delayed)
            else:
                applied = _limiter(plant, previous, dt_control)
            # The privileged signal: the true plant's q̈ at this sample for a candidate torque.
            oracle = _acceleration_oracle(segment, t, q, dq, applied) if needs_oracle else None
            command, state = controller(t, q_read, dq_read, ref, state, plant_acceleration=oracle)
            if delay_samples:
                arriving, tau = pending, delayed
                pending = np.array(command, dtype=float)
            else:
                arriving, tau = command, applied(command)
            log_q[k], log_dq[k], log_tau[k] = q, dq, tau
            for key in fields:
                signals[key].append(getattr(state, key))
            if extra:
                _log_conditions(extra, q_read, dq_read, command, arriving, tau, segment, t)
            if not math.isfinite(np.sum(command)) and not np.isfinite(command).all():
                diverged, message = True, f"diverged at t = {t:.4f} s: the torque is not finite"
                stop = k + 1
                break
            if k == steps:
                break
            tau_held = log_tau[k].copy()
            previous = tau_held
            x = np.concatenate([q, dq])
            dynamics = _held_dynamics(segment, tau_held)
            for j in range(substeps):
                x = rk4_step_timed(dynamics, t + j * h, x, h)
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
    logged = {key: np.asarray(value, dtype=float) for key, value in signals.items()}
    logged |= {key: np.asarray(value, dtype=float) for key, value in extra.items()}
    return Result(
        t=t_all[:stop],
        q=log_q[:stop],
        dq=log_dq[:stop],
        q_ref=np.ascontiguousarray(r_q[:stop]),
        dq_ref=np.ascontiguousarray(r_dq[:stop]),
        ddq_ref=np.ascontiguousarray(r_ddq[:stop]),
        tau=log_tau[:stop],
        signals=logged,
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
        dt_control=dt_control,
        diverged=diverged,
        message=message,
    )


def _limiter(plant: Plant, previous: Array, dt: float) -> Callable[[Array], Array]:
    """u ↦ the torque the drives apply for the command u after ``previous`` (no delay)."""
    return lambda command: plant.limit(command, previous, dt)


def _constant(tau: Array) -> Callable[[Array], Array]:
    """u ↦ τ whatever u: with a delay the coming period's torque is already decided."""
    return lambda command: tau


def _log_conditions(
    extra: dict[str, list[Any]],
    q_read: Array,
    dq_read: Array,
    command: Array,
    arriving: Array,
    tau: Array,
    plant: Plant,
    t: float,
) -> None:
    """Append this sample's values of the condition signals that are on."""
    value: Any
    for key, series in extra.items():
        match key:
            case "q_measured":
                value = q_read
            case "dq_measured":
                value = dq_read
            case "tau_command":
                value = command
            case "saturated":  # the limits changed what reached the drive
                value = np.asarray(tau) != np.asarray(arriving)
            case _:
                value = plant.disturbance_at(t)
        series.append(np.array(value, dtype=float))


@functools.cache
def _logged_fields(state_type: Any) -> tuple[str, ...]:
    """The names :func:`~robustarm.control.base.logged_signals` records, per state type."""
    return tuple(f.name for f in dataclasses.fields(state_type) if f.metadata.get("log", True))
