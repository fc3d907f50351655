"""The compiled path of :func:`robustarm.simulate.simulate`: run the loop, build the Result.

Which plants and controllers it takes, and how they are packed: :mod:`robustarm.fast.packing`.
Batches of runs: :mod:`robustarm.fast.batch`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast.packing import PackedController, PackedModel, prepare
from robustarm.metrics import RUNNING_ROWS, SETTLING_TOLERANCE
from robustarm.options import OK, divergence_message
from robustarm.plant import Plant
from robustarm.result import Result
from robustarm.trajectories import Trajectory
from robustarm.types import Array

# -- one run -----------------------------------------------------------------------------------


def sample_references(trajectory: Trajectory, t: Array, n: int) -> tuple[Any, Array]:
    ref = trajectory(t)
    refs = np.ascontiguousarray(np.stack([ref.q, ref.dq, ref.ddq]), dtype=float)
    if refs.shape != (3, t.size, n):
        raise ValueError(
            f"the trajectory gives {refs.shape[1:]} references: expected {(t.size, n)}"
        )
    return ref, refs


def unpack_signals(
    packed: PackedController, signals: Array, stop: int, lead: tuple[int, ...] = ()
) -> dict[str, Array]:
    """(..., S, rows) → name → (..., rows[:stop], *shape)."""
    out: dict[str, Array] = {}
    start = 0
    for name, shape in packed.signals:
        size = int(np.prod(shape))
        block = signals[..., start : start + size, :stop]  # (..., size, T)
        block = np.moveaxis(block, -2, -1).reshape((*lead, block.shape[-1], *shape))
        out[name] = np.ascontiguousarray(block)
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
    packed: tuple[PackedModel, PackedController] | str | None = None,
) -> Result:
    """The compiled path of :func:`robustarm.simulate.simulate` (the same Result to rounding).

    options : a :class:`robustarm.simulate.SimulationOptions` (this layer sits below it);
    q, dq : the initial state. ``progress`` is called after the run (which takes milliseconds)
    with the same arguments the reference loop would have passed along the way. ``packed``:
    :func:`prepare`'s answer.
    """
    steps, dt_control, bound = options.steps, options.dt_control, options.divergence_bound
    if packed is None:
        packed = prepare(plant, controller)
    if isinstance(packed, str):
        raise ValueError(f"engine='compiled' cannot run this plant and controller: {packed}")
    pmodel, pctrl = packed
    from robustarm.fast import loops  # imports numba: on the first compiled run only
    from robustarm.fast.compiled import scratch

    n = plant.n
    t = np.arange(steps + 1) * dt_control
    ref, refs = sample_references(trajectory, t, n)
    x = np.concatenate([q, dq])
    T = steps + 1
    series = np.empty((3, T, n))
    signals = np.empty((pctrl.n_signals, T))
    acc = np.zeros((RUNNING_ROWS, n))
    buffers = scratch(n, tree=pmodel.is_tree or pctrl.model.is_tree)
    ref0 = type(ref)(ref.q[0], ref.dq[0], ref.ddq[0])
    run_one = loops.single_loop(pctrl.kind, pctrl.model.family, pmodel.family)
    status, k, _rho = run_one(
        pctrl.model.spec(), pmodel.spec(), pctrl.Kp, pctrl.Kd, pctrl.Q,
        pctrl.initial_params(q, dq, ref0), pctrl.rho_law, pctrl.kp_gain, pctrl.kd_gain, refs,
        float(dt_control), int(options.substeps), float(bound), 1, 0.0, SETTLING_TOLERANCE,
        x, series, signals, acc, False, *buffers,
    )  # fmt: skip
    stop = k + 1
    if progress is not None:
        done = steps if status == OK else k
        for j in range(1000, done + 1, 1000):
            progress(j, steps)
    return Result(
        t=t[:stop],
        q=series[0, :stop],
        dq=series[1, :stop],
        q_ref=np.ascontiguousarray(ref.q[:stop], dtype=float),
        dq_ref=np.ascontiguousarray(ref.dq[:stop], dtype=float),
        ddq_ref=np.ascontiguousarray(ref.ddq[:stop], dtype=float),
        tau=series[2, :stop],
        signals=unpack_signals(pctrl, signals, stop),
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
        dt_control=dt_control,
        diverged=status != OK,
        message=divergence_message(status, k, dt_control, bound),
    )


__all__ = ["sample_references", "simulate_compiled", "unpack_signals"]
