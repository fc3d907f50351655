"""The compiled sampled-data loop, built per (law, model family, plant family) and cached.

:func:`single_loop` is the whole sampled-data loop of :func:`robustarm.simulate.simulate` for
one run; :func:`batch_loop` runs it over a batch in parallel (numba ``prange``). Each is made by
a factory for one key — the controller's law (a constant, so numba prunes the other laws'
branches before typing them) and the packed classes of the controller's model and the plant
(:mod:`robustarm.fast.packed`, which choose the family's arithmetic when typed) — so a two-link
robust run compiles the two-link robust loop only. Each is cached on disk (``cache=True``) and
closes over the :func:`~robustarm.fast.compiled.fingerprint` of the files its code comes from,
so an edit to one law recompiles only the loops that use it.
"""

from __future__ import annotations

import functools
import inspect
from pathlib import Path
from types import FunctionType
from typing import Any

import numba
import numpy as np
from numba import prange

from robustarm import metrics, options
from robustarm.control.computed_torque import computed_torque_law
from robustarm.control.pd_plus import pd_plus_law
from robustarm.control.robust import robust_law
from robustarm.fast import compiled, packed
from robustarm.fast.compiled import FAMILIES, GAINS, OPTIONS, RHO_LAWS, state_derivative
from robustarm.fast.packing import CT, LAWS, PD_PLUS, ROBUST
from robustarm.integrators import rk4_combine, rk4_stage
from robustarm.metrics import accumulate_sample
from robustarm.options import OK, state_status, torque_status


def _make_run_one(law: int, stamp: int) -> Any:
    def run_one(
        model: Any,
        plant: Any,
        Kp: Any,
        Kd: Any,
        Q: Any,
        cpar: Any,
        rho_law: Any,
        kp_gain: Any,
        kd_gain: Any,
        refs: Any,
        dt: float,
        substeps: int,
        bound: float,
        log_every: int,
        late_start: float,
        tolerance: float,
        x: Any,
        series: Any,
        signals: Any,
        acc: Any,
        with_metrics: bool,
        vectors: Any,
        matrices: Any,
        stages: Any,
        work: Any,
    ) -> tuple[int, int, float]:
        """One closed-loop run; see :func:`robustarm.fast.engine.simulate_compiled`.

        refs (3, steps + 1, n): q_d, q̇_d, q̈_d at t_k = k·dt. x (2n,) the initial state,
        overwritten with the last one. vectors, matrices, stages and work
        (:func:`~robustarm.fast.compiled.scratch`) are scratch: the loop allocates nothing.
        Logged every ``log_every`` samples into ``series`` (3, rows, n: q, q̇, τ) and
        ``signals`` (S, rows: the controller state's logged fields in their order). Returns
        (status, k_last, ρ at k_last).
        """
        _ = stamp  # part of the cache key: see the module docstring
        n = x.shape[0] // 2
        steps = refs.shape[1] - 1
        h = dt / substeps
        rows = series.shape[1]
        q, dq = x[:n], x[n:]
        e, de, y, tau, tau_prev = vectors[0], vectors[1], vectors[2], vectors[3], vectors[4]
        y_pd, w, ddq, gv = vectors[5], vectors[6], vectors[7], vectors[8]
        Bm, Cm, Kpm, Kdm = matrices[0], matrices[1], matrices[2], matrices[3]
        for i in range(n):
            tau_prev[i] = 0.0
        xi, Qxi, xs, ks = stages[0], stages[1], stages[2], stages[3:7]
        K_norm, epsilon, from_plant, filter_time = cpar[0], cpar[1], cpar[2] > 0, cpar[5]
        # ρ, V and V̇ are carried from sample to sample as RobustState carries them.
        rho, V, Vdot, t_prev = cpar[3], cpar[4], cpar[6], np.nan
        for k in range(steps + 1):
            t = k * dt
            q_d, dq_d, ddq_d = refs[0, k], refs[1, k], refs[2, k]
            if law == CT:
                computed_torque_law(model, Kp, Kd, q, dq, q_d, dq_d, ddq_d, e, de, y, tau, work)
            elif law == ROBUST:
                rho, V, Vdot = robust_law(
                    model, plant, rho_law, Q, Kp, Kd, K_norm, epsilon, from_plant, filter_time,
                    t, t_prev, rho, V, Vdot, q, dq, q_d, dq_d, ddq_d, xi, Qxi, y_pd, y, w, Bm,
                    gv, tau, ddq, work,
                )  # fmt: skip
                t_prev = t
            else:
                pd_plus_law(
                    model, kp_gain, kd_gain, q, dq, q_d, dq_d, ddq_d, e, de, Bm, Cm, gv, Kpm,
                    Kdm, tau, work,
                )  # fmt: skip
            if with_metrics:
                late = t >= late_start
                accumulate_sample(acc, k, t, (k - 1) * dt, late, q_d, q, tau, tau_prev, tolerance)
            if k % log_every == 0 and k // log_every < rows:
                r = k // log_every
                for i in range(n):
                    series[0, r, i] = q[i]
                    series[1, r, i] = dq[i]
                    series[2, r, i] = tau[i]
                # The logged fields of the law's state class, in its field order.
                if law == CT:  # ComputedTorqueState: y
                    for i in range(n):
                        signals[i, r] = y[i]
                elif law == ROBUST:  # RobustState: rho, V, Vdot, z, w
                    signals[0, r] = rho
                    signals[1, r] = V
                    signals[2, r] = Vdot
                    for i in range(n):
                        signals[3 + i, r] = Qxi[n + i]
                        signals[3 + n + i, r] = w[i]
                else:  # PDPlusState: Kp, Kd
                    for i in range(n):
                        for j in range(n):
                            signals[i * n + j, r] = Kpm[i, j]
                            signals[n * n + i * n + j, r] = Kdm[i, j]
            status = torque_status(tau)
            if status != OK:
                return status, k, rho
            if k == steps:
                break
            # The torque is held over [t_k, t_{k+1}); RK4 with `substeps` steps (ZOH).
            # One call site for ẋ, so that LLVM inlines the plant's dynamics into the loop.
            for _s in range(substeps):
                for stage in range(4):
                    if stage == 0:
                        for i in range(2 * n):
                            xs[i] = x[i]
                    else:
                        c = h if stage == 3 else 0.5 * h
                        for i in range(2 * n):
                            xs[i] = rk4_stage(x[i], c, ks[stage - 1, i])
                    state_derivative(plant, xs, tau, ks[stage], work)
                for i in range(2 * n):
                    x[i] = rk4_combine(x[i], h, ks[0, i], ks[1, i], ks[2, i], ks[3, i])
            status = state_status(x, bound)
            if status != OK:
                return status, k, rho
        return OK, steps, rho

    return run_one


# The single loop a batch loop calls: a global of each batch loop (see batch_loop), never set here.
run_one: Any = None


def _make_run_batch(law: int, model_class: type, plant_class: type, stamp: int) -> Any:
    def run_batch(
        model_theta: Any,
        model_fv: Any,
        model_fs: Any,
        plant_theta: Any,
        plant_fv: Any,
        plant_fs: Any,
        Kp: Any,
        Kd: Any,
        Q: Any,
        cpar: Any,
        rho_law: Any,
        kp_gain: Any,
        kd_gain: Any,
        refs: Any,
        dt: float,
        substeps: int,
        bound: float,
        log_every: int,
        late_start: float,
        tolerance: float,
        x: Any,
        series: Any,
        signals: Any,
        acc: Any,
        status: Any,
        last: Any,
        rho_final: Any,
        with_metrics: bool,
        vectors: Any,
        matrices: Any,
        stages: Any,
        work: Any,
    ) -> None:
        """The single loop for every b of a batch (axis 0 of the per-run arrays), in parallel.

        ``with_metrics`` is an argument (always True) rather than a constant in the call: a
        literal ``True`` types as ``Literal[bool]``, a signature of its own, and so compiled the
        single loop a second time for every batch loop.
        """
        _ = law, stamp
        for b in prange(x.shape[0]):
            model = model_class(model_theta[b], model_fv, model_fs)
            plant = plant_class(plant_theta[b], plant_fv, plant_fs)
            s, k, r = run_one(
                model, plant, Kp, Kd, Q, cpar[b], rho_law, kp_gain, kd_gain, refs, dt, substeps,
                bound, log_every, late_start, tolerance, x[b], series[b], signals[b], acc[b],
                with_metrics, vectors[b], matrices[b], stages[b], work[b],
            )  # fmt: skip
            status[b] = s
            last[b] = k
            rho_final[b] = r

    return run_batch


# The constants the loops read at compile time come from these files (packed: the kinds of the
# ρ laws and gains).
_CONSTANTS = [Path(inspect.getsourcefile(m) or "") for m in (metrics, options, packed)]


def loop_files(law: int, model_class: type, plant_class: type) -> list[Path]:
    """The source files the loop of this key is compiled from."""
    # The loop's own body is in this file (numba checks it too); its law's kernel is a root.
    roots: list[Any] = [
        (computed_torque_law, robust_law, pd_plus_law)[law],
        FAMILIES[model_class], FAMILIES[plant_class], state_derivative, rk4_stage, rk4_combine,
        accumulate_sample,
    ]  # fmt: skip
    if law == ROBUST:
        roots.append(RHO_LAWS)
    if law == PD_PLUS:
        roots.append(GAINS)
    return sorted({*compiled.reachable_files(roots), *_CONSTANTS, Path(__file__)})


@functools.cache
def single_loop(law: int, model_class: type, plant_class: type) -> Any:
    """The compiled loop of one run of ``law`` (packing's code) on these packed classes."""
    if law not in range(len(LAWS)):
        raise ValueError(f"law = {law!r}: expected one of {dict(enumerate(LAWS))}")
    stamp = compiled.fingerprint(loop_files(law, model_class, plant_class))
    run_one = compiled.named_for(_make_run_one(law, stamp), LAWS[law], model_class, plant_class)
    loop = numba.njit(cache=True, **OPTIONS)(run_one)
    compiled.guard_disk_cache(loop)
    return loop


@functools.cache
def batch_loop(law: int, model_class: type, plant_class: type) -> Any:
    """:func:`single_loop` over a batch in parallel, per run model and plant parameters."""
    stamp = compiled.fingerprint(loop_files(law, model_class, plant_class))
    made = _make_run_batch(law, model_class, plant_class, stamp)
    # numba keys a cached closure by its cells' pickled contents, and a dispatcher pickles with
    # a fresh id in every process: closing over the single loop missed the cache every time
    # (each campaign worker recompiled its batch loop). The single loop is a global instead.
    run_batch = FunctionType(
        made.__code__,
        {**made.__globals__, "run_one": single_loop(law, model_class, plant_class)},
        made.__name__,
        made.__defaults__,
        made.__closure__,
    )
    run_batch.__qualname__ = made.__qualname__
    compiled.named_for(run_batch, LAWS[law], model_class, plant_class)
    loop = numba.njit(cache=True, parallel=True, **OPTIONS)(run_batch)
    compiled.guard_disk_cache(loop)
    return loop


__all__ = ["batch_loop", "loop_files", "single_loop"]
