"""The sampled-data closed loop: a digital controller, a zero-order hold and the plant.

At every sample t_k = k·T_s (computed from k, never accumulated) the controller reads q, q̇ and
the reference and returns a torque that is held until t_{k+1}; between samples the plant is
integrated by fixed-step RK4 with ``substeps`` steps per period.

Two engines run this loop. The *reference* engine below is plain Python over the model and
controller objects and runs anything that follows the protocols. The *compiled* engine
(:mod:`robustarm.fast`) is this loop generated as C around the controller's library that
``robustarm export`` writes, compiled once per content hash; ``engine="auto"`` (the default)
takes it whenever it can (a C compiler found, every part with a C form) and gives the same
Result to rounding.

Real-hardware conditions (docs/conditions.md) run in both engines: sensors (noise,
quantization, differenced velocity), a one-sample computation delay, and the plant's actuator
limits, disturbance and payload change. Within one sample they act in the order
measure → controller → delay → rate limit → torque limit → plant + disturbance.
"""

from __future__ import annotations

import dataclasses
import functools
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast.packing import ENGINES, Engine, mujoco_support, prepare
from robustarm.hardware.sensors import Sensors
from robustarm.integrators import rk4_step_timed
from robustarm.options import (
    CONDITION_SIGNALS,
    OK,
    check_options,
    divergence_message,
    run_bytes,
    state_status,
    torque_status,
)
from robustarm.plant import Plant
from robustarm.resources import check_memory
from robustarm.result import Result
from robustarm.trajectories import Reference, Trajectory
from robustarm.types import Array

DELAYS = (0, 1)
# The series the loop itself adds to Result.signals when a condition is on (beside the
# controller's own): the measured state, the command before the delay and the limits, which
# joints the limits changed, and the disturbance at each sample.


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


@dataclass(frozen=True)
class SimulationOptions:
    """The options of one run (see :func:`simulate`), checked when made.

    t_final [s] a whole number of sample periods dt_control [s]; substeps RK4 steps per
    period; q0, dq0 (n,) the initial state (None: zeros); divergence_bound on max |x|;
    sensors what the controller reads (None: the true state); delay_samples 0 or 1.
    """

    t_final: float
    dt_control: float = 1e-3
    substeps: int = 1
    q0: Array | None = None
    dq0: Array | None = None
    divergence_bound: float = 1e6
    sensors: Sensors | None = None
    delay_samples: int = 0
    steps: int = field(init=False, repr=False, compare=False)  # samples after t = 0

    def __post_init__(self) -> None:
        steps = check_options(self.t_final, self.dt_control, self.substeps, self.divergence_bound)
        object.__setattr__(self, "steps", steps)
        object.__setattr__(self, "substeps", int(self.substeps))
        delay = self.delay_samples
        if isinstance(delay, bool) or delay not in DELAYS:
            raise ValueError(f"delay_samples = {delay!r}: expected one of {DELAYS}")
        object.__setattr__(self, "delay_samples", int(delay))
        if self.sensors is not None and not isinstance(self.sensors, Sensors):
            raise TypeError(f"sensors = {self.sensors!r}: expected a robustarm.hardware.Sensors")

    def initial_state(self, n: int) -> tuple[Array, Array]:
        """Copies of q0 and dq0 for an arm of n joints (zeros where None)."""
        q = np.zeros(n) if self.q0 is None else np.array(self.q0, dtype=float)
        dq = np.zeros(n) if self.dq0 is None else np.array(self.dq0, dtype=float)
        if q.shape != (n,) or dq.shape != (n,):
            raise ValueError(f"q0 and dq0 must each have {n} values")
        return q, dq

    def check_memory(self, n: int) -> None:
        """ValueError, with the figure and the way out, when a run of this length on an arm of
        n joints would need more memory than :func:`robustarm.resources.memory_limit`."""
        check_memory(
            f"a run of {self.steps + 1:,} samples",
            run_bytes(n, self.steps),
            "shorten t_final or raise dt_control (a campaign or simulate_batch keeps metrics "
            "only: keep_series = False, or every log_every-th sample)",
        )

    def active_sensors(self, n: int) -> Sensors | None:
        """The sensors, or None when they would read the true state anyway."""
        if self.sensors is None:
            return None
        self.sensors.check_size(n)
        return self.sensors if self.sensors.active else None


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
    plant and controller (closed-form models, Lagrangian chains and Pinocchio trees of revolute
    and prismatic joints; every law ``export`` writes; a C compiler on the machine) and the
    reference loop otherwise; ``"compiled"`` insists (ValueError if it
    cannot); ``"reference"`` always runs the Python loop.

    sensors : what the controller reads instead of the true q, q̇ (default: the true state);
    delay_samples : 0, or 1 for a controller that runs one sample late (the torque computed at
    t_k is applied over [t_{k+1}, t_{k+2}); zero torque over the first period). Both, and the
    plant's actuator limits, disturbance and payload change, run in the compiled loop as in the
    reference loop (MuJoCo plants: no payload change compiled). ``Result.q, dq`` stay the true
    state and ``Result.tau`` the applied torque; the loop adds ``q_measured``/``dq_measured``
    (sensors), ``tau_command`` (the controller's output; with a delay or actuator limits),
    ``saturated`` (1.0 where the limits changed the torque reaching the drive, per joint) and
    ``tau_disturbance`` (τ_d(t_k)) to ``Result.signals``.
    """
    options = SimulationOptions(
        t_final=t_final, dt_control=dt_control, substeps=substeps, q0=q0, dq0=dq0,
        divergence_bound=divergence_bound, sensors=sensors, delay_samples=delay_samples,
    )  # fmt: skip
    return run_simulation(plant, controller, trajectory, options, progress=progress, engine=engine)


def run_simulation(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    options: SimulationOptions,
    *,
    progress: Callable[[int, int], None] | None = None,
    engine: Engine = "auto",
) -> Result:
    """:func:`simulate` with its options as one :class:`SimulationOptions`."""
    if engine not in ENGINES:
        raise ValueError(f"engine = {engine!r}: expected one of {ENGINES}")
    n = plant.n
    options.check_memory(n)
    sensors = options.active_sensors(n)
    q, dq = options.initial_state(n)
    packed: Any = "the reference engine was asked for"
    if engine != "reference":
        # A MuJoCo plant runs compiled too where the law has C: the loop calls MuJoCo's mj_step.
        packed = (
            prepare(plant, controller)
            if plant.engine is None
            else (mujoco_support(plant, controller))
        )
    if engine == "compiled" and isinstance(packed, str):
        raise ValueError(f"engine='compiled' cannot run this: {packed}")
    if isinstance(packed, str) and engine == "auto":
        _say_once_if_no_compiler(packed)
        if plant.engine is not None:  # MuJoCo steps the plant: the exported C controls it
            controller = _exported_controller(controller)
    if not isinstance(packed, str):
        from robustarm.fast import engine as fast_engine
        from robustarm.resources import ConfigError

        try:
            return fast_engine.simulate_compiled(
                plant, controller, trajectory, options, q=q, dq=dq, progress=progress,
                packed=packed,
            )  # fmt: skip
        except ConfigError:  # a part the C generator cannot write (e.g. a custom ρ law)
            if engine == "compiled":
                raise
    return _simulate_reference(
        plant, controller, trajectory, options, q=q, dq=dq, sensors=sensors, progress=progress
    )


def _exported_controller(controller: Controller) -> Controller:
    """``controller``'s exported C library in its place where it has one (not the privileged
    V̇, which only the compiled loop can give), else ``controller`` itself."""
    from robustarm.fast import packing

    privileged = getattr(controller, "needs_plant_acceleration", False)
    if packing.law_without_c(controller) is not None or privileged:
        return controller
    from robustarm.fast.controller_lib import CompiledController
    from robustarm.fast.toolchain import CompilerMissingError
    from robustarm.resources import ConfigError

    try:
        return CompiledController(controller)
    except (CompilerMissingError, ConfigError):
        return controller


@functools.cache
def _say_once_if_no_compiler(reason: str) -> None:
    """The one line a machine without a C compiler gets (once per process)."""
    from robustarm.fast.toolchain import INSTALL

    if reason == INSTALL:
        warnings.warn(INSTALL, RuntimeWarning, stacklevel=4)


def _simulate_reference(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    options: SimulationOptions,
    *,
    q: Array,
    dq: Array,
    sensors: Sensors | None,
    progress: Callable[[int, int], None] | None,
) -> Result:
    """The sampled-data loop in Python over the objects: runs every model and controller.

    One sample k: the sensors read the true (q, q̇) → the controller computes the command u_k →
    the delay passes u_k (or, one sample late, u_{k−1}; 0 at k = 0) to the drives → rate limit →
    torque limit give the applied τ_k → the plant, with its disturbance, is integrated over
    [t_k, t_{k+1}) under τ_k held, with the model in force at t_k.
    """
    n = plant.n
    steps, dt_control, substeps = options.steps, options.dt_control, options.substeps
    delay_samples, divergence_bound = options.delay_samples, options.divergence_bound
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
    status, stop = OK, steps + 1
    mujoco_run = None if plant.engine is None else plant.engine.new_run()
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
            status = torque_status(np.asarray(command, dtype=float))
            if status != OK:
                stop = k + 1
                break
            if k == steps:
                break
            tau_held = log_tau[k].copy()
            previous = tau_held
            x = np.concatenate([q, dq])
            if mujoco_run is not None:  # MuJoCo steps the plant (models/tree/mujoco_engine.py)
                x = segment.engine.advance(mujoco_run, x, tau_held, t, h, substeps,
                                           segment.disturbance_at)  # fmt: skip
            else:
                dynamics = _held_dynamics(segment, tau_held)
                for j in range(substeps):
                    x = rk4_step_timed(dynamics, t + j * h, x, h)
            status = state_status(x, divergence_bound)
            if status != OK:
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
        diverged=status != OK,
        message=divergence_message(status, stop - 1, dt_control, divergence_bound),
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
