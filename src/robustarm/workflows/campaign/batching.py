"""A chunk's runs as few compiled batches: group the runs that differ only in their arms.

A campaign's runs mostly share a controller design and differ in the sampled plant (or the
controller's model) parameters. Such runs are one :func:`~robustarm.fast.simulate_batch` call:
the parameters become rows of ``plant_params`` / ``model_params`` and the metrics are computed
while the runs go, with no series stored. Closed-form arms and Pinocchio trees batch alike;
runs that the compiled engine cannot run (a law or model without a C form) go through
:func:`robustarm.simulate.simulate` one by one. Real-arm conditions batch too: runs that share
them batch together, each with its own sensor noise seed.

A key includes the packed parameters' length, so trees of different sizes never share a batch.

Determinism: a batch runs every member through the same compiled single-run loop, so a run's
row does not depend on which other runs shared its chunk (tested: identical tables for chunk
sizes 1 and many). The rows of the two paths differ in one documented way: for a run that
diverged, the batch's late-window metrics are NaN (the late window is the last part of the
*planned* run), where :meth:`Result.metrics` takes the last part of what was run.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from robustarm.config.builders import Experiment
from robustarm.fast.batch import simulate_batch
from robustarm.fast.loop import description
from robustarm.fast.packing import Prepared, mujoco_support, prepare
from robustarm.simulate import run_simulation

Metrics = dict[str, Any]


def _bytes(*arrays: Any) -> tuple[bytes, ...]:
    return tuple(np.ascontiguousarray(a, dtype=float).tobytes() for a in arrays)


def _packed(experiment: Experiment) -> Prepared | None:
    """The compiled loop's plant and controller, or None where the run needs the reference
    loop."""
    packed = prepare(experiment.plant, experiment.controller)
    return None if isinstance(packed, str) else packed


Packed = Prepared


def batch_key(experiment: Experiment) -> Hashable | None:
    """What a run shares with the runs it can be batched with, or None (no compiled form).

    Everything the compiled loop takes except the two models' packed parameters and the
    initial state, which are per-run rows of a batch.
    """
    return _key(experiment, _packed(experiment))


def _key(experiment: Experiment, packed: Packed | None) -> Hashable | None:
    if packed is None:
        return None
    design = _design(experiment.controller)
    if design is None:
        return None
    plant = packed.plant
    options = experiment.options
    sensors = options.sensors
    if sensors is not None:  # each run draws its own noise: the seed is a per-run row
        sensors = dataclasses.replace(sensors, seed=0)
    conditions = description(
        sensors, options.delay_samples, experiment.plant.actuators,
        experiment.plant.disturbance, experiment.plant.payload_change,
    )  # fmt: skip
    if conditions is None:
        return None
    return (
        plant.family,
        plant.theta.shape,
        _bytes(plant.fv, plant.fs),
        design,
        conditions,
        # The references are computed from the trajectory's config (a frozen dataclass).
        repr(experiment.config.trajectory),
        tuple(
            (name, getattr(options, name))
            for name in ("t_final", "dt_control", "substeps", "divergence_bound")
        ),
    )


def _design(controller: Any) -> Hashable | None:
    """Every number of the law; of its model only the family and size where the batch can vary
    a closed form's parameters per run (a loop per distinct model), else all of it too."""
    law = [getattr(controller, f.name) for f in dataclasses.fields(controller)
           if f.init and f.name != "model"]  # fmt: skip
    model = controller.model
    if hasattr(getattr(model, "_kernels", None), "PARAMETER_NAMES"):
        shown: Any = (type(model).__qualname__, model.theta.shape, model.joint_friction)
    else:
        shown = model
    return description(type(controller).__qualname__, law, shown)


def _initial(experiments: Sequence[Experiment], name: str, n: int) -> np.ndarray:
    rows = [getattr(e.options, name) for e in experiments]
    return np.stack([np.zeros(n) if r is None else np.asarray(r, dtype=float) for r in rows])


def _batch_metrics(
    experiments: Sequence[Experiment], packed: Sequence[Packed], *, threads: int
) -> list[Metrics]:
    """One simulate_batch call for runs with one batch_key; their metrics, in order."""
    first = experiments[0]
    # The packed parameters: a closed form's theta, or a packed Pinocchio tree.
    plant_rows = np.stack([p.plant.theta for p in packed])
    model_rows = np.stack([p.model.theta for p in packed])
    n = first.plant.n
    options = first.options
    batch = simulate_batch(
        first.plant,
        first.controller,
        first.trajectory,
        t_final=options.t_final,
        dt_control=options.dt_control,
        substeps=options.substeps,
        divergence_bound=options.divergence_bound,
        plant_params=plant_rows,
        model_params=model_rows,
        q0=_initial(experiments, "q0", n),
        dq0=_initial(experiments, "dq0", n),
        keep_series=False,
        threads=threads,
        sensors=options.sensors,
        delay_samples=options.delay_samples,
        noise_seeds=[
            0 if e.options.sensors is None else e.options.sensors.seed for e in experiments
        ],
    )
    out = []
    for b in range(batch.size):
        metrics: Metrics = {key: value[b] for key, value in batch.metrics.items()}
        metrics["diverged"] = bool(batch.diverged[b])
        metrics["message"] = batch.messages[b]
        metrics["t_final"] = float(batch.samples[b] - 1) * batch.dt_control
        out.append(metrics)
    return out


def chunk_metrics(experiments: Sequence[Experiment], *, threads: int = 1) -> list[Metrics]:
    """The metrics of every experiment, in order: batched where the compiled engine can.

    threads : threads per batch. A campaign's parallelism comes from its executor (one
    worker process per core), so one thread per worker avoids oversubscribing the cores.
    """
    groups: dict[Hashable, list[tuple[int, Packed]]] = {}
    alone: list[int] = []
    for i, experiment in enumerate(experiments):
        packed = _packed(experiment)  # once per run: the key and the batch rows both need it
        key = _key(experiment, packed)
        if key is None or packed is None:
            alone.append(i)
        else:
            groups.setdefault(key, []).append((i, packed))
    out: list[Metrics | None] = [None] * len(experiments)
    for group in groups.values():
        members = [i for i, _ in group]
        rows = _batch_metrics(
            [experiments[i] for i in members], [p for _, p in group], threads=threads
        )
        for i, metrics in zip(members, rows, strict=True):
            out[i] = metrics

    def alone_metrics(i: int) -> Metrics:
        e = experiments[i]
        return run_simulation(e.plant, e.controller, e.trajectory, e.options).metrics()

    # MuJoCo plants run one by one, each in the compiled loop that calls mj_step with the GIL
    # let go: threads run them side by side (each run has its own mjData); the others in turn.
    side_by_side = [i for i in alone if threads > 1 and _mujoco_compiled(experiments[i])]
    threaded = set(side_by_side)
    for i in alone:
        if i not in threaded:
            out[i] = alone_metrics(i)
    if side_by_side:
        with ThreadPoolExecutor(min(threads, len(side_by_side))) as pool:
            for i, metrics in zip(side_by_side, pool.map(alone_metrics, side_by_side),
                                  strict=True):  # fmt: skip
                out[i] = metrics
    return [m for m in out if m is not None]


def _mujoco_compiled(experiment: Experiment) -> bool:
    plant = experiment.plant
    return plant.engine is not None and mujoco_support(plant, experiment.controller) is None
