"""Batches: many runs of one controller design on perturbed plants, compiled and in parallel.

The plant's packed entries that differ between the runs (and from the plant's own) are read
per run by one compiled loop (:mod:`robustarm.fast.loop`); the others are folded into it. Runs
whose *controller's* model differs are grouped, one loop per distinct model: the model's numbers
are constants of its C, as in the library ``export`` writes (the law's own numbers are set at
run time, so designs that differ only in them share one build)."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.control.base import Controller
from robustarm.fast.engine import logged_layout, sample_references, unpack_signals
from robustarm.fast.packing import prepare, run_time_entries
from robustarm.metrics import (
    ACC_SATURATED,
    RUNNING_ROWS,
    SETTLING_TOLERANCE,
    finish_running_metrics,
)
from robustarm.options import OK, check_options, divergence_message, run_bytes
from robustarm.plant import Plant
from robustarm.resources import check_memory
from robustarm.result import Result
from robustarm.trajectories import Trajectory
from robustarm.types import Array, Index

# -- batches -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class BatchResult:
    """A batch of B runs of one controller design on perturbed plants (batch axis first).

    t : (T',) the logged sample times, every ``log_every``-th sample; q, dq, tau : (B, T', n)
    (None when the series were not kept); q_ref, dq_ref, ddq_ref : (T', n), shared; signals :
    name → (B, T', ...); metrics : name → (B, n) or (B,), computed while the runs went, at
    every sample; diverged : (B,); messages : B strings; samples : (B,) the samples each run
    made at the full rate. Samples after a run's divergence are NaN.
    """

    t: Array
    q: Array | None
    dq: Array | None
    tau: Array | None
    q_ref: Array
    dq_ref: Array
    ddq_ref: Array
    signals: dict[str, Array]
    metrics: dict[str, Array]
    diverged: Array
    messages: tuple[str, ...]
    samples: Any  # (B,) int
    dt_control: float
    log_every: int
    joint_units: tuple[str, ...] = ()

    @property
    def size(self) -> int:
        return int(self.diverged.shape[0])

    def _repr_html_(self) -> str:
        """In a notebook: each metric's spread over the runs (of its worst joint) and the
        errors of up to 50 runs, or a histogram of the late error when no series were kept."""
        from robustarm import display

        rows: dict[str, str] = {"runs": f"{self.size}", "diverged": f"{int(self.diverged.sum())}"}
        for name, values in self.metrics.items():
            worst = np.asarray(values, dtype=float)
            worst = worst.max(axis=-1) if worst.ndim == 2 else worst
            finite = worst[np.isfinite(worst)]
            if finite.size:
                low, mid, high = np.quantile(finite, [0.0, 0.5, 1.0])
                rows[name] = f"{low:.3g} / {mid:.3g} / {high:.3g}"
        table = display.metrics_table(rows, header=("metric (worst joint)", "min / median / max"))
        t_end = float(self.t[-1]) if self.t.size else 0.0
        title = f"BatchResult: {self.size} runs to t = {t_end:g} s"
        if self.q is not None:
            errors = self.q_ref[None, :, :] - self.q[:50]
            plot = display.error_plot(
                self.t, errors, title="position error", units=self.joint_units
            )
        else:
            plot = display.histogram(
                np.asarray(self.metrics["late_max_error"]).max(axis=-1),
                title="late max error, worst joint",
                unit="rad",
            )
        return display.card(title, table, plot)

    def result(self, b: int) -> Result:
        """Run b as a :class:`~robustarm.result.Result` (needs the series at every sample)."""
        if self.q is None or self.dq is None or self.tau is None or self.log_every != 1:
            raise ValueError("result(b) needs keep_series=True and log_every=1")
        stop = int(self.samples[b])
        return Result(
            t=self.t[:stop],
            q=self.q[b, :stop],
            dq=self.dq[b, :stop],
            q_ref=self.q_ref[:stop],
            dq_ref=self.dq_ref[:stop],
            ddq_ref=self.ddq_ref[:stop],
            tau=self.tau[b, :stop],
            signals={k: v[b, :stop] for k, v in self.signals.items()},
            joint_units=self.joint_units,
            dt_control=self.dt_control,
            diverged=bool(self.diverged[b]),
            message=self.messages[b],
        )


def _batch_rows(name: str, value: Array | None, default: Array, B: int | None) -> Array:
    if value is None:
        return default
    array = np.asarray(value, dtype=float)
    if array.ndim != 2 or (B is not None and array.shape[0] != B):
        raise ValueError(f"{name} has shape {array.shape}: expected (B, {default.shape[-1]})")
    if array.shape[1] != default.shape[-1]:
        raise ValueError(f"{name} has {array.shape[1]} columns: expected {default.shape[-1]}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")
    return array


def simulate_batch(
    plant: Plant,
    controller: Controller,
    trajectory: Trajectory,
    *,
    t_final: float,
    dt_control: float = 1e-3,
    substeps: int = 1,
    plant_params: Array | None = None,
    model_params: Array | None = None,
    q0: Array | None = None,
    dq0: Array | None = None,
    divergence_bound: float = 1e6,
    log_every: int = 1,
    keep_series: bool = True,
    late_fraction: float = 0.5,
    threads: int | None = None,
    sensors: Any = None,
    delay_samples: int = 0,
    noise_seeds: Any = None,
) -> BatchResult:
    """Run a batch of closed loops compiled and in parallel (threads over the compiled loop).

    plant_params : (B, P) packed parameters of the plant's model, one row per run (a closed
    form's ``theta``, e.g. ``TwoLinkParams.as_array()`` order, or a packed tree; default: the
    plant's own for every run); model_params : (B, P) the same for the controller's model (a
    closed form; one loop per distinct row); q0, dq0 : (n,) or (B, n).
    B is the common leading size of whichever of these is batched (1 if none is).
    log_every : keep every ``log_every``-th sample of the series (the metrics see every one);
    keep_series : False keeps metrics only. threads : threads (default: every core); the numbers
    do not depend on it. sensors, delay_samples : as :func:`~robustarm.simulate.simulate`'s
    (the plant's own conditions — actuator limits, a disturbance, a payload change — come with
    it); noise_seeds : (B,) each run's sensor noise seed (default: ``sensors.seed`` for all).
    Each run equals :func:`~robustarm.simulate.simulate` of the same plant and controller.
    """
    from robustarm.fast.conditions import Conditions, noise_table
    from robustarm.fast.loop import compiled_loop

    steps = check_options(t_final, dt_control, substeps, divergence_bound)
    if int(log_every) != log_every or log_every < 1:
        raise ValueError(f"log_every = {log_every!r}: expected an integer >= 1")
    if not 0 < late_fraction <= 1:
        raise ValueError(f"late_fraction = {late_fraction!r}: expected 0 < late_fraction <= 1")
    packed = prepare(plant, controller)
    if isinstance(packed, str):
        raise ValueError(f"simulate_batch needs the compiled engine: {packed}")
    n = plant.n
    sizes = {
        name: np.shape(v)[0]
        for name, v in (("plant_params", plant_params), ("model_params", model_params))
        if v is not None
    }
    sizes |= {
        name: np.shape(v)[0]
        for name, v in (("q0", q0), ("dq0", dq0))
        if v is not None and np.ndim(v) == 2
    }
    if len(set(sizes.values())) > 1:
        raise ValueError(f"batch sizes differ: {sizes}")
    B = int(next(iter(sizes.values()), 1))
    if B < 1:
        raise ValueError("the batch is empty")
    plant_theta = _batch_rows("plant_params", plant_params, packed.plant.theta, B)
    model_theta = _batch_rows("model_params", model_params, packed.model.theta, B)
    plant_theta = np.broadcast_to(plant_theta, (B, plant_theta.shape[-1]))
    model_theta = np.broadcast_to(model_theta, (B, model_theta.shape[-1]))

    def initial(name: str, value: Array | None) -> Array:
        v = np.zeros(n) if value is None else np.asarray(value, dtype=float)
        if v.shape not in ((n,), (B, n)):
            raise ValueError(f"{name} has shape {v.shape}: expected ({n},) or ({B}, {n})")
        return np.broadcast_to(v, (B, n))

    q, dq = initial("q0", q0), initial("dq0", dq0)
    t_all = np.arange(steps + 1) * dt_control
    refs = sample_references(trajectory, steps, dt_control, n)
    x = np.ascontiguousarray(np.concatenate([q, dq], axis=1))
    rows = steps // log_every + 1 if keep_series else 0
    draws = sum(Conditions.of(plant, sensors, delay_samples).noise_columns)
    check_memory(
        f"a batch of {B:,} runs keeping {rows:,} samples each",
        run_bytes(n, max(rows - 1, 0), B)
        + float(steps + 1) * 3 * n * 8  # the references
        + float(B) * (steps + 1) * draws * 8,  # the sensors' noise tables
        "keep fewer samples (log_every, keep_series=False) or split the batch",
    )
    # the plant's numbers (run_time_entries: the build single runs share) and any other entry
    # the batch varies
    differ = np.flatnonzero((plant_theta != packed.plant.theta).any(0))
    varying = tuple(sorted(set(run_time_entries(packed.plant)) | {int(k) for k in differ}))
    P = np.ascontiguousarray(plant_theta[:, list(varying)], dtype=float)
    if sensors is not None:
        sensors.check_size(n)
    conditions = Conditions.of(plant, sensors, delay_samples)
    after = None if plant.payload_change is None else plant.payload_change.model
    seeds = np.broadcast_to(
        np.asarray(getattr(sensors, "seed", 0) if noise_seeds is None else noise_seeds), (B,)
    )
    layout = logged_layout(controller, n) + conditions.signals(n)
    size = sum(int(np.prod(shape)) for _, shape in layout)
    series = np.full((B, 3, rows, n), np.nan)
    signals = np.full((B, size, rows), np.nan)
    acc = np.zeros((B, RUNNING_ROWS, n))
    outcome = np.zeros(B, dtype=np.int64)
    rho_final = np.zeros(B)
    late_start = float(t_all[0] + (1 - late_fraction) * (t_all[-1] - t_all[0]))
    cores = threads if threads is not None else (os.cpu_count() or 1)
    for members, design in _by_model(controller, model_theta, packed.model.theta):
        loop = compiled_loop(plant.model, design, varying, conditions, after)
        whole = members.size == B
        parts = [
            a if whole else np.ascontiguousarray(a[members]) for a in (P, x, series, signals, acc)
        ]
        out, rho = loop.run(
            parts[0], parts[1], refs, dt=float(dt_control), substeps=int(substeps),
            bound=float(divergence_bound), log_every=int(log_every), rows=rows,
            late_start=late_start, tolerance=SETTLING_TOLERANCE, series=parts[2],
            signals=parts[3], acc=parts[4], threads=cores,
            noise=noise_table(conditions, steps, seeds[members], threads=cores),
        )  # fmt: skip
        if not whole:
            x[members], series[members], signals[members], acc[members] = parts[1:]
        outcome[members], rho_final[members] = out, rho
    status, last = np.divmod(outcome, steps + 1)
    samples = last + 1
    complete = status == OK
    metrics: dict[str, Array] = dict(
        finish_running_metrics(acc, samples.astype(float), dt_control, complete=complete)
    )
    if any(name == "rho" for name, _ in layout):
        metrics["rho_final"] = rho_final
    if conditions.actuators is not None:  # as Result.metrics: the share of samples limited
        metrics["saturated_fraction"] = acc[:, ACC_SATURATED, :] / samples[:, None]
    logged = slice(0, rows * log_every, log_every)
    return BatchResult(
        t=t_all[logged],
        q=series[:, 0] if keep_series else None,
        dq=series[:, 1] if keep_series else None,
        tau=series[:, 2] if keep_series else None,
        q_ref=refs[0, logged],  # read-only views of the shared samples
        dq_ref=refs[1, logged],
        ddq_ref=refs[2, logged],
        signals=unpack_signals(layout, signals, rows, (B,)),
        metrics=metrics,
        diverged=~complete,
        messages=tuple(
            divergence_message(int(s), int(k), dt_control, divergence_bound)
            for s, k in zip(status, last, strict=True)
        ),
        samples=samples,
        dt_control=dt_control,
        log_every=int(log_every),
        joint_units=tuple(getattr(plant.model, "joint_units", ())),
    )


def _by_model(controller: Any, rows: Array, own: Array) -> list[tuple[Index, Any]]:
    """The runs (indices) per distinct controller model row, each with its controller."""
    unique, inverse = np.unique(rows, axis=0, return_inverse=True)
    groups = []
    for u, row in enumerate(unique):
        members = np.flatnonzero(inverse.ravel() == u)
        design = controller
        if not np.array_equal(row, own):
            model = controller.model
            names = getattr(getattr(model, "_kernels", None), "PARAMETER_NAMES", None)
            if names is None:
                raise ValueError(
                    "model_params: only a closed-form controller model can vary within a batch "
                    f"(a {type(model).__name__} is given whole, one controller per model)"
                )
            design = dataclasses.replace(
                controller, model=model.replace(**dict(zip(names, map(float, row), strict=True)))
            )
        groups.append((members, design))
    return groups


__all__ = ["BatchResult", "simulate_batch"]
