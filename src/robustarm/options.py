"""The options of a simulation run, checked once for both engines and for batches, and the
rules that end a run early (its status codes and messages), shared by both engines."""

from __future__ import annotations

from typing import Any

import numpy as np

# How a run ended: the codes the compiled loop returns and the reference loop uses alike.
OK, TORQUE_NOT_FINITE, STATE_NOT_FINITE, BOUND_EXCEEDED = 0, 1, 2, 3
STATUS_NAMES = ("ok", "torque not finite", "state not finite", "bound exceeded")

# What the loops log beside the law's signals where a real-arm condition is on, in this order.
CONDITION_SIGNALS = ("q_measured", "dq_measured", "tau_command", "saturated", "tau_disturbance")


def torque_status(tau: Any) -> int:
    """The rule on the torque at each sample, in both engines: TORQUE_NOT_FINITE where an
    entry of τ (n,) is NaN or infinite, else OK (the compiled loop's C: fast/loop_c.py)."""
    return OK if np.isfinite(tau).all() else TORQUE_NOT_FINITE


def state_status(x: Any, bound: float) -> int:
    """The rule on the state after each sample period, in both engines: STATE_NOT_FINITE where
    an entry of x = [q; q̇] is NaN or infinite, BOUND_EXCEEDED where max |x| > bound, else OK
    (the compiled loop's C: fast/loop_c.py)."""
    x = np.asarray(x)
    if not np.isfinite(x).all():
        return STATE_NOT_FINITE
    return BOUND_EXCEEDED if float(np.abs(x).max(initial=0.0)) > bound else OK


def divergence_message(status: int, k: int, dt_control: float, bound: float) -> str:
    """Result.message of a run that stopped at sample k with ``status`` ("" for OK).

    A torque is checked at its own sample t_k; the state after integrating over
    [t_k, t_{k+1}), so its divergence is dated t_{k+1}.
    """
    if status == TORQUE_NOT_FINITE:
        return f"diverged at t = {k * dt_control:.4f} s: the torque is not finite"
    t_next = (k + 1) * dt_control
    if status == STATE_NOT_FINITE:
        return f"diverged at t = {t_next:.4f} s: the state is not finite"
    if status == BOUND_EXCEEDED:
        return f"diverged at t = {t_next:.4f} s: |state| exceeded the bound {bound:g}"
    return ""


# The most RK4 steps one run may take (samples × substeps): about an hour compiled and far
# longer on the reference loop; past it a typo (substeps = 1e20) would hang instead of failing.
MAX_INTEGRATION_STEPS = 10**9


def check_options(t_final: float, dt_control: float, substeps: int, bound: float) -> int:
    """The number of samples after t = 0, or ValueError naming the option that is wrong."""
    if not (np.isfinite(dt_control) and dt_control > 0):
        raise ValueError(f"dt_control = {dt_control!r}: expected a positive sample period [s]")
    if not (np.isfinite(t_final) and t_final > 0):
        raise ValueError(f"t_final = {t_final!r}: expected a positive duration [s]")
    whole = isinstance(substeps, int | np.integer) or (
        isinstance(substeps, float) and substeps.is_integer()
    )
    if isinstance(substeps, bool) or not whole or substeps < 1:
        raise ValueError(f"substeps = {_short(substeps)}: expected an integer >= 1")
    if substeps > MAX_INTEGRATION_STEPS:
        raise ValueError(
            f"substeps = {_short(substeps)}: expected at most {MAX_INTEGRATION_STEPS:.0e} RK4 "
            "steps per sample period"
        )
    if not bound > 0:
        raise ValueError(f"divergence_bound = {bound!r}: expected a positive number")
    samples = t_final / dt_control
    if samples * substeps > MAX_INTEGRATION_STEPS:
        raise ValueError(
            f"t_final = {t_final!r}: t_final / dt_control × substeps = {samples * substeps:.3g} "
            f"RK4 steps, over the {MAX_INTEGRATION_STEPS:.0e} one run may take; shorten t_final "
            "or use fewer substeps"
        )
    steps = round(samples)
    if steps < 1 or abs(steps * dt_control - t_final) > 1e-9 * max(1.0, t_final):
        raise ValueError(
            f"t_final = {t_final!r} is not a whole number of sample periods dt_control = "
            f"{dt_control!r}"
        )
    return int(steps)


# What one logged sample of a run costs in memory [bytes], for an arm of n joints: the series
# q, q̇, τ, q_d, q̇_d, q̈_d and up to 4n + 8 controller signals as float64, kept twice (the
# reference loop's per-sample lists, then the Result's arrays), plus the lists' small arrays.
def sample_bytes(n: int) -> int:
    return 2 * 8 * (10 * n + 8) + 8 * 112


def run_bytes(n: int, steps: int, runs: int = 1) -> float:
    """About the memory ``runs`` runs of ``steps`` logged samples after t = 0 need [bytes]."""
    return float(runs) * (steps + 1) * sample_bytes(n)


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:40]}… ({len(text)} characters)"


__all__ = [
    "BOUND_EXCEEDED",
    "MAX_INTEGRATION_STEPS",
    "OK",
    "STATE_NOT_FINITE",
    "STATUS_NAMES",
    "TORQUE_NOT_FINITE",
    "check_options",
    "divergence_message",
    "run_bytes",
    "sample_bytes",
    "state_status",
    "torque_status",
]
