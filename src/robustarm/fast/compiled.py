"""The compiled closed loop: numba compiles the models' and laws' own kernels into one loop.

Importing this module imports numba and registers with it every function marked in
:mod:`robustarm.kernels`: each :func:`~robustarm.kernels.kernel` is compiled from its own
body (``register_jitable``), each primitive from its loop, and each boundary is given the
implementation below, which works on *packed* objects instead of Python objects:

* a model or plant is ``(kind, theta, fv, fs)``: :data:`TWO_LINK` or :data:`SCARA` with theta
  the closed form's packed parameters, or :data:`TREE` with theta a rigid-body tree packed by
  :func:`robustarm.fast.tree_pack.pack_tree` (its recursive algorithms:
  :mod:`robustarm.fast.rigid_body`), and its viscous and Coulomb friction coefficients (n,);
* a ρ law is ``(kind, params)`` (:data:`RHO_FIXED` ``[ρ]``, :data:`RHO_BOUND`
  ``[α, Q_M, Φ, B_M]``, :data:`RHO_ADAPTIVE` ``[K, ρ0, dead zone, V̇ threshold, σ, ρ_max]``);
* a PD+ gain is ``(kind, M, P)``: :data:`GAIN_CONSTANT` (M = K), :data:`GAIN_PROPORTIONAL`
  (P rows k, c; M the constant off-diagonal part) or :data:`GAIN_DERIVATIVE` (P rows h, r, s).

:func:`run_one` is the whole sampled-data loop of :func:`robustarm.simulate.simulate` for one
run; :func:`run_batch` runs it over a batch in parallel (numba ``prange``). Both are cached on
disk (``cache=True``). numba only checks the file of the function it caches, so each entry
point closes over a fingerprint of every source file whose code it compiles: an edit to a
model or a law changes the fingerprint and forces a recompile instead of a stale cache.
"""

from __future__ import annotations

import hashlib
import inspect
from pathlib import Path
from typing import Any

import numba
import numpy as np
from numba import prange
from numba.extending import overload, register_jitable

import robustarm.control
import robustarm.integrators  # noqa: F401
from robustarm import kernels as ops
from robustarm.control import base as control_base
from robustarm.control import gains as control_gains
from robustarm.control import rho as control_rho
from robustarm.control.computed_torque import computed_torque_law
from robustarm.control.pd_plus import pd_plus_law
from robustarm.control.robust import robust_law
from robustarm.fast import rigid_body
from robustarm.integrators import rk4_combine, rk4_stage
from robustarm.metrics import (
    ACC_EFFORT,
    ACC_FINAL,
    ACC_LAST_OUT,
    ACC_LATE_COUNT,
    ACC_LATE_MAX,
    ACC_LATE_SUM_SQ,
    ACC_MAX,
    ACC_MAX_TAU,
    ACC_SUM_SQ,
    ACC_TV,
)
from robustarm.models.closed_form import scara, two_link

# Model kinds, controller kinds, ρ laws and gains of the packed objects.
TWO_LINK, SCARA, TREE = 0, 1, 2
CT, ROBUST, PD_PLUS = 0, 1, 2
RHO_FIXED, RHO_BOUND, RHO_ADAPTIVE = 0, 1, 2
GAIN_CONSTANT, GAIN_PROPORTIONAL, GAIN_DERIVATIVE = 0, 1, 2

# Run status codes returned by run_one.
OK, TORQUE_NOT_FINITE, STATE_NOT_FINITE, BOUND_EXCEEDED = 0, 1, 2, 3


# Compiled without numba's reference counting (NRT): every array the loop touches is allocated
# by NumPy outside it, and with NRT each call into a small kernel would pay an atomic
# increment and decrement per array argument — measured at 5–10x the kernels' arithmetic.
OPTIONS: dict[str, Any] = {"_nrt": False, "error_model": "numpy"}

# These are inlined at numba's IR level into the loop: LLVM's inliner declines calls with this
# many (exploded array) arguments, and a call costs more than the arithmetic of a 2-joint arm.
INLINED = {
    "computed_torque_law", "robust_law", "pd_plus_law", "unit_vector_into", "torque_into",
}  # fmt: skip

for _f in ops.KERNELS:
    register_jitable(inline="always" if _f.__name__ in INLINED else "never", **OPTIONS)(_f)


def _register_loop(f: Any, loop: Any, inline: Any = "never") -> None:
    options: Any = OPTIONS
    overload(f, strict=False, jit_options=options, inline=inline)(lambda *args, **kwargs: loop)


for _f, _loop in ops.COMPILED_AS.items():
    _register_loop(_f, _loop)


# -- dynamics of packed models -----------------------------------------------------------------


def scratch(n: int, batch: tuple[int, ...] = (), *, tree: bool = False) -> tuple[Any, ...]:
    """The scratch arrays of :func:`run_one` (vectors, matrices, stages, work), with leading
    ``batch`` axes, for models of n joints (``tree``: a :data:`TREE` model or plant among them,
    whose recursions keep per-body rows in work)."""
    rows = max(3 * n + 4, rigid_body.WORK_ROWS) if tree else 3 * n + 4
    return (
        np.zeros((*batch, 9, n)),
        np.zeros((*batch, 4, n, n)),
        np.zeros((*batch, 7, 2 * n)),
        np.zeros((*batch, rows, n)),
    )


@register_jitable(inline="always", **OPTIONS)
def _terms(model: Any, q: Any, dq: Any, B: Any, C: Any, g: Any) -> None:
    kind, theta = model[0], model[1]
    if kind == TWO_LINK:
        two_link.mass_matrix_into(theta, q, B)
        two_link.coriolis_into(theta, q, dq, C)
        two_link.gravity_into(theta, q, g)
    elif kind == SCARA:
        scara.mass_matrix_into(theta, q, B)
        scara.coriolis_into(theta, q, dq, C)
        scara.gravity_into(theta, q, g)


@register_jitable(**OPTIONS)
def friction_entry(fv: float, fs: float, dq: float) -> float:
    """F_v q̇ + F_s sgn(q̇) of one joint (eq. 2.48), as :class:`~robustarm.models.Friction`."""
    return fv * dq + fs * np.sign(dq)


@register_jitable(**OPTIONS)
def _inverse_dynamics(model: Any, q: Any, dq: Any, y: Any, out: Any, work: Any) -> None:
    """out = B(q) y + (C(q, q̇) q̇ + F(q̇)) + g(q), the sums in the order of models.base."""
    n = q.shape[0]
    fv, fs = model[2], model[3]
    if model[0] == TREE:  # one recursive Newton–Euler pass, as PinocchioModel.inverse_dynamics
        rigid_body.rnea_into(model[1], q, dq, y, out, work)
        for i in range(n):
            out[i] = out[i] + friction_entry(fv[i], fs[i], dq[i])
        return
    B, C, g = work[0:n, :n], work[n : 2 * n, :n], work[3 * n, :n]
    _terms(model, q, dq, B, C, g)
    for i in range(n):
        by, cd = 0.0, 0.0
        for j in range(n):
            by += B[i, j] * y[j]
            cd += C[i, j] * dq[j]
        out[i] = by + ((cd + friction_entry(fv[i], fs[i], dq[i])) + g[i])


@register_jitable(inline="always", **OPTIONS)
def _forward_dynamics(model: Any, q: Any, dq: Any, tau: Any, out: Any, work: Any) -> None:
    """out = B⁻¹(τ − n(q, q̇)) by a Cholesky factorisation of B (symmetric positive definite)."""
    n = q.shape[0]
    fv, fs = model[2], model[3]
    if model[0] == TREE:  # the articulated-body algorithm on τ − F(q̇), as PinocchioModel's
        for i in range(n):
            out[i] = tau[i] - friction_entry(fv[i], fs[i], dq[i])
        rigid_body.aba_into(model[1], q, dq, out, out, work)
        return
    B, C, L, g = work[0:n, :n], work[n : 2 * n, :n], work[2 * n : 3 * n, :n], work[3 * n, :n]
    _terms(model, q, dq, B, C, g)
    for i in range(n):
        cd = 0.0
        for j in range(n):
            cd += C[i, j] * dq[j]
        out[i] = tau[i] - ((cd + friction_entry(fv[i], fs[i], dq[i])) + g[i])
    if n == 2:  # the two-link arm: Cramer's rule is a third of the latency of a factorisation
        det = B[0, 0] * B[1, 1] - B[0, 1] * B[1, 0]
        r0, r1 = out[0], out[1]
        out[0] = (B[1, 1] * r0 - B[0, 1] * r1) / det
        out[1] = (B[0, 0] * r1 - B[1, 0] * r0) / det
        return
    # B = L Lᵀ, then forward and back substitution in place in out.
    for j in range(n):
        s = B[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        L[j, j] = np.sqrt(s)
        for i in range(j + 1, n):
            s = B[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    for i in range(n):
        s = out[i]
        for k in range(i):
            s -= L[i, k] * out[k]
        out[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= L[k, i] * out[k]
        out[i] = s / L[i, i]


def _inverse_dynamics_into(model: Any, q: Any, dq: Any, y: Any, out: Any, work: Any) -> None:
    _inverse_dynamics(model, q, dq, y, out, work)


def _mass_and_bias_into(model: Any, q: Any, dq: Any, B: Any, nb: Any, work: Any) -> None:
    n = q.shape[0]
    fv, fs = model[2], model[3]
    if model[0] == TREE:  # B by the CRBA, n by Newton–Euler with q̈ = 0 (Pinocchio's nle)
        rigid_body.crba_into(model[1], q, B, work)
        rigid_body.bias_into(model[1], q, dq, nb, work)
        for i in range(n):
            nb[i] = nb[i] + friction_entry(fv[i], fs[i], dq[i])
        return
    C, g = work[n : 2 * n, :n], work[3 * n, :n]
    _terms(model, q, dq, B, C, g)
    for i in range(n):
        cd = 0.0
        for j in range(n):
            cd += C[i, j] * dq[j]
        nb[i] = (cd + friction_entry(fv[i], fs[i], dq[i])) + g[i]


def _model_terms_into(model: Any, q: Any, dq: Any, B: Any, C: Any, g: Any, work: Any) -> None:
    if model[0] == TREE:
        rigid_body.terms_into(model[1], q, dq, B, C, g, work)
        return
    _terms(model, q, dq, B, C, g)


def _plant_acceleration_into(plant: Any, q: Any, dq: Any, tau: Any, out: Any, work: Any) -> None:
    _forward_dynamics(plant, q, dq, tau, out, work)


def _rho_update(
    law: Any, rho: float, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
) -> float:
    kind, p = law[0], law[1]
    if kind == RHO_FIXED:
        return p[0]
    if kind == RHO_BOUND:
        return control_rho.bound_rho(p[0], p[1], p[2], p[3], xi_norm, K_norm)
    return control_rho.adaptive_rho_step(p[0], p[1], p[2], p[3], p[4], p[5], rho, z_norm, Vdot, dt)


def _gain_into(gain: Any, e: Any, de: Any, out: Any) -> None:
    kind, M, P = gain[0], gain[1], gain[2]
    n = e.shape[0]
    for i in range(n):
        for j in range(n):
            out[i, j] = M[i, j]
    if kind == GAIN_PROPORTIONAL:
        for i in range(n):
            out[i, i] = control_gains.proportional_gain_entry(P[0, i], P[1, i], e[i])
    elif kind == GAIN_DERIVATIVE:
        for i in range(n):
            out[i, i] = control_gains.derivative_gain_entry(P[0, i], P[1, i], P[2, i], e[i], de[i])


_SUBSTITUTES = {
    "inverse_dynamics_into": (control_base.inverse_dynamics_into, _inverse_dynamics_into),
    "model_terms_into": (control_base.model_terms_into, _model_terms_into),
    "mass_and_bias_into": (control_base.mass_and_bias_into, _mass_and_bias_into),
    "plant_acceleration_into": (control_base.plant_acceleration_into, _plant_acceleration_into),
    "rho_update": (control_rho.rho_update, _rho_update),
    "gain_into": (control_gains.gain_into, _gain_into),
}
if set(_SUBSTITUTES) != set(ops.BOUNDARIES):
    raise RuntimeError(f"compiled substitutes {sorted(_SUBSTITUTES)} != {sorted(ops.BOUNDARIES)}")
for _name, (_boundary, _impl) in _SUBSTITUTES.items():
    _register_loop(_boundary, _impl, "always")


def source_files() -> list[Path]:
    """Every source file whose code the compiled loop is built from."""
    files = {Path(__file__)}
    functions = [*ops.KERNELS, *ops.COMPILED_AS.values(), *ops.BOUNDARIES.values()]
    files |= {Path(inspect.getsourcefile(f) or "") for f in functions}
    files.add(Path(inspect.getsourcefile(ops) or ""))
    return sorted(files)


def fingerprint() -> int:
    """A hash of every source file the compiled loop is built from (and numba's version)."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in source_files():
        digest.update(str(path.name).encode())
        digest.update(path.read_bytes())
    return int(digest.hexdigest()[:15], 16)


FINGERPRINT = fingerprint()


# -- the loop ----------------------------------------------------------------------------------


def _make_run_one(stamp: int) -> Any:
    def run_one(
        model: Any,
        plant: Any,
        ckind: int,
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
        overwritten with the last one. vectors, matrices, stages and work (:func:`scratch`) are
        scratch: the loop allocates nothing. Logged every ``log_every`` samples into ``series``
        (3, rows, n: q, q̇, τ) and ``signals`` (S, rows). Returns (status, k_last, ρ at k_last).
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
        last_out = -1.0
        for k in range(steps + 1):
            t = k * dt
            q_d, dq_d, ddq_d = refs[0, k], refs[1, k], refs[2, k]
            if ckind == CT:
                computed_torque_law(model, Kp, Kd, q, dq, q_d, dq_d, ddq_d, e, de, y, tau, work)
            elif ckind == ROBUST:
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
                outside = False
                for i in range(n):
                    err = q_d[i] - q[i]
                    a = abs(err)
                    acc[ACC_SUM_SQ, i] += err * err
                    acc[ACC_MAX, i] = max(acc[ACC_MAX, i], a)
                    if late:
                        acc[ACC_LATE_SUM_SQ, i] += err * err
                        acc[ACC_LATE_MAX, i] = max(acc[ACC_LATE_MAX, i], a)
                    acc[ACC_FINAL, i] = a
                    acc[ACC_MAX_TAU, i] = max(acc[ACC_MAX_TAU, i], abs(tau[i]))
                    if k > 0:
                        acc[ACC_TV, i] += abs(tau[i] - tau_prev[i])
                        acc[ACC_EFFORT, 0] += tau_prev[i] ** 2 * (t - (k - 1) * dt)
                    tau_prev[i] = tau[i]
                    outside = outside or a > tolerance
                if late:
                    acc[ACC_LATE_COUNT, 0] += 1.0
                if outside:
                    last_out = k
                acc[ACC_LAST_OUT, 0] = last_out
            if k % log_every == 0 and k // log_every < rows:
                r = k // log_every
                for i in range(n):
                    series[0, r, i] = q[i]
                    series[1, r, i] = dq[i]
                    series[2, r, i] = tau[i]
                if ckind == CT:
                    for i in range(n):
                        signals[i, r] = y[i]
                elif ckind == ROBUST:
                    signals[0, r] = rho
                    signals[1, r] = V
                    signals[2, r] = Vdot
                    for i in range(n):
                        signals[3 + i, r] = Qxi[n + i]
                        signals[3 + n + i, r] = w[i]
                else:
                    for i in range(n):
                        for j in range(n):
                            signals[i * n + j, r] = Kpm[i, j]
                            signals[n * n + i * n + j, r] = Kdm[i, j]
            for i in range(n):
                if not np.isfinite(tau[i]):
                    return TORQUE_NOT_FINITE, k, rho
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
                    _state_derivative(plant, xs, tau, ks[stage], work)
                for i in range(2 * n):
                    x[i] = rk4_combine(x[i], h, ks[0, i], ks[1, i], ks[2, i], ks[3, i])
            largest = 0.0
            for i in range(2 * n):
                if not np.isfinite(x[i]):
                    return STATE_NOT_FINITE, k, rho
                largest = max(largest, abs(x[i]))
            if largest > bound:
                return BOUND_EXCEEDED, k, rho
        return OK, steps, rho

    return numba.njit(cache=True, **OPTIONS)(run_one)


@register_jitable(inline="always", **OPTIONS)
def _state_derivative(plant: Any, x: Any, tau: Any, out: Any, work: Any) -> None:
    """ẋ = [q̇, q̈] of the plant at x = [q, q̇] under the held τ."""
    n = x.shape[0] // 2
    for i in range(n):
        out[i] = x[n + i]
    _forward_dynamics(plant, x[:n], x[n:], tau, out[n:], work)


run_one = _make_run_one(FINGERPRINT)


def _make_run_batch(stamp: int) -> Any:
    def run_batch(
        model_kind: int,
        model_theta: Any,
        model_fv: Any,
        model_fs: Any,
        plant_kind: int,
        plant_theta: Any,
        plant_fv: Any,
        plant_fs: Any,
        ckind: int,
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
        vectors: Any,
        matrices: Any,
        stages: Any,
        work: Any,
    ) -> None:
        """:func:`run_one` for every b of a batch (axis 0 of the per-run arrays), in parallel."""
        _ = stamp
        for b in prange(x.shape[0]):
            model = (model_kind, model_theta[b], model_fv, model_fs)
            plant = (plant_kind, plant_theta[b], plant_fv, plant_fs)
            s, k, r = run_one(
                model, plant, ckind, Kp, Kd, Q, cpar[b], rho_law, kp_gain, kd_gain, refs, dt,
                substeps, bound, log_every, late_start, tolerance, x[b], series[b], signals[b],
                acc[b], True, vectors[b], matrices[b], stages[b], work[b],
            )  # fmt: skip
            status[b] = s
            last[b] = k
            rho_final[b] = r

    return numba.njit(cache=True, parallel=True, **OPTIONS)(run_batch)


run_batch = _make_run_batch(FINGERPRINT)
