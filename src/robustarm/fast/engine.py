"""The compiled path of :func:`robustarm.simulate.simulate`: run the C loop, build the Result.

Which plants and controllers it takes: :mod:`robustarm.fast.packing`; the loop itself:
:mod:`robustarm.fast.loop`. Batches of runs: :mod:`robustarm.fast.batch`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast import buffers
from robustarm.fast.packing import Prepared, mujoco_support, prepare, run_time_entries
from robustarm.metrics import RUNNING_ROWS, SETTLING_TOLERANCE
from robustarm.options import OK, divergence_message
from robustarm.plant import Plant
from robustarm.result import Result
from robustarm.trajectories import Trajectory
from robustarm.types import Array

# Sampled references by (trajectory, grid): a frozen trajectory is a value, so its samples on one
# grid serve every run that follows (a campaign's, a tuning's, a notebook's repeated runs; for
# the seed's arm sampling is ~2 ms of a ~7 ms 10 s run). Keyed by the trajectory's repr (exact
# floats, -0.0 apart from 0.0); kept read-only and at most REFERENCES_BYTES in all.
_REFERENCES: dict[tuple[Any, ...], Array] = {}
REFERENCES_BYTES = 32 << 20


def sample_references(trajectory: Trajectory, steps: int, dt: float, n: int) -> Array:
    """(3, steps + 1, n) read-only: q_d, q̇_d, q̈_d at t_k = k·dt (k = 0 … steps)."""
    params = getattr(type(trajectory), "__dataclass_params__", None)  # a frozen dataclass
    frozen = dataclasses.is_dataclass(trajectory) and bool(getattr(params, "frozen", False))
    key = (type(trajectory), repr(trajectory), int(steps), float(dt), int(n)) if frozen else None
    if key is not None and key in _REFERENCES:
        return _REFERENCES[key]
    t = np.arange(steps + 1) * dt
    ref = trajectory(t)
    refs = np.ascontiguousarray(np.stack([ref.q, ref.dq, ref.ddq]), dtype=float)
    if refs.shape != (3, t.size, n):
        raise ValueError(
            f"the trajectory gives {refs.shape[1:]} references: expected {(t.size, n)}"
        )
    refs.setflags(write=False)
    if key is not None and refs.nbytes <= REFERENCES_BYTES:
        while _REFERENCES and sum(a.nbytes for a in _REFERENCES.values()) + refs.nbytes > (
            REFERENCES_BYTES
        ):
            _REFERENCES.pop(next(iter(_REFERENCES)))  # the oldest first
        _REFERENCES[key] = refs
    return refs


def logged_layout(controller: Controller, n: int) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """The names and per-sample shapes of what the reference loop logs for ``controller``:
    the fields of its state class (:func:`~robustarm.control.base.logged_signals`), read from
    the state it starts from at rest; the C law's ``*_log`` writes them in this order."""
    from robustarm.control.base import logged_signals
    from robustarm.trajectories import Reference

    zeros = np.zeros(n)
    state = controller.init(zeros, zeros, Reference(zeros, zeros, zeros))
    return tuple((name, np.shape(value)) for name, value in logged_signals(state).items())


def unpack_signals(
    layout: tuple[tuple[str, tuple[int, ...]], ...], signals: Array, stop: int,
    lead: tuple[int, ...] = (),
) -> dict[str, Array]:  # fmt: skip
    """(..., S, rows) → name → (..., rows[:stop], *shape): views of ``signals`` where the
    layout allows (a scalar signal is a row of it; a vector one a transposed block)."""
    out: dict[str, Array] = {}
    start = 0
    for name, shape in layout:
        size = math.prod(shape)
        block = signals[..., start : start + size, :stop]  # (..., size, T)
        out[name] = block.swapaxes(-2, -1).reshape((*lead, block.shape[-1], *shape))
        start += size
    return out


def simulate_compiled(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    options: Any,
    *,
    q: Array,
    dq: Array,
    progress: Callable[[int, int], None] | None = None,
    packed: Prepared | str | None = None,
) -> Result:
    """The compiled path of :func:`robustarm.simulate.simulate` (the same Result to rounding).

    options : a :class:`robustarm.simulate.SimulationOptions` (this layer sits below it);
    q, dq : the initial state. ``progress`` is called after the run (which takes milliseconds)
    with the same arguments the reference loop would have passed along the way. ``packed``:
    :func:`prepare`'s answer. A MuJoCo plant (``plant.engine``) is stepped by MuJoCo's
    ``mj_step`` from the C (:func:`~robustarm.fast.packing.mujoco_support` says when).
    """
    from robustarm.fast.conditions import Conditions, noise_table
    from robustarm.fast.loop import compiled_loop

    steps, dt_control, bound = options.steps, options.dt_control, options.divergence_bound
    mujoco = plant.engine is not None
    if mujoco:
        packed = mujoco_support(plant, controller)
    elif packed is None:
        packed = prepare(plant, controller)
    if isinstance(packed, str):
        raise ValueError(f"engine='compiled' cannot run this plant and controller: {packed}")
    n = plant.n
    sensors = options.active_sensors(n)
    conditions = Conditions.of(plant, sensors, options.delay_samples)
    after = None if plant.payload_change is None else plant.payload_change.model
    varying: tuple[int, ...] = ()
    P = np.zeros((1, 0))
    if isinstance(packed, Prepared) and not mujoco:  # the plant's numbers read at run time
        varying = run_time_entries(packed.plant)
        P = np.ascontiguousarray(packed.plant.theta[list(varying)][None, :], dtype=float)
    loop = compiled_loop(plant.model, controller, varying, conditions, after, mujoco=mujoco)
    run = None
    if mujoco:  # this run's MjData, stepped at T_s / substeps (MujocoEngine.advance)
        plant.engine.model.opt.timestep = dt_control / options.substeps
        run = ([plant.engine.model], [plant.engine.new_run()])
    layout = loop.memo.get("layout")
    if layout is None:  # its law's state at rest, once per loop: 80 µs of each run otherwise
        layout = logged_layout(controller, n) + conditions.signals(n)
        loop.memo["layout"] = layout
    refs = sample_references(trajectory, steps, dt_control, n)
    x = np.concatenate([q, dq])[None, :].astype(float)
    T = steps + 1
    # t, the series and the signals: views of one block of memory, a spare one where free
    S = loop.signal_rows
    memory = buffers.block(T * (1 + 3 * n + S))
    t = np.multiply(np.arange(T), dt_control, out=memory[:T])
    series = memory[T : T * (1 + 3 * n)].reshape(1, 3, T, n)
    signals = memory[T * (1 + 3 * n) :].reshape(1, S, T)
    acc = np.zeros((1, RUNNING_ROWS, n))
    noise = noise_table(conditions, steps, [0 if sensors is None else sensors.seed])
    outcome, _rho = loop.run(
        P, x, refs, dt=float(dt_control), substeps=int(options.substeps),
        bound=float(bound), log_every=1, rows=T, late_start=0.0, tolerance=SETTLING_TOLERANCE,
        series=series, signals=signals, acc=acc, noise=noise, mujoco=run, metrics=False,
    )  # fmt: skip
    buffers.keep(memory)
    status, k = divmod(int(outcome[0]), steps + 1)
    stop = k + 1
    if progress is not None:
        done = steps if status == OK else k
        for j in range(1000, done + 1, 1000):
            progress(j, steps)
    return Result(
        t=t[:stop],
        q=series[0, 0, :stop],
        dq=series[0, 1, :stop],
        q_ref=refs[0, :stop],  # read-only views of the shared samples
        dq_ref=refs[1, :stop],
        ddq_ref=refs[2, :stop],
        tau=series[0, 2, :stop],
        signals=unpack_signals(layout, signals[0], stop),
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
        dt_control=dt_control,
        diverged=status != OK,
        message=divergence_message(status, k, dt_control, bound),
    )


__all__ = ["logged_layout", "sample_references", "simulate_compiled", "unpack_signals"]
