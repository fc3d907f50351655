"""The options of a simulation run, checked once for both engines and for batches, and the
rules that end a run early (its status codes and messages), shared by both engines."""

from __future__ import annotations

import numpy as np

# How a run ended: the codes the compiled loop returns and the reference loop uses alike.
OK, TORQUE_NOT_FINITE, STATE_NOT_FINITE, BOUND_EXCEEDED = 0, 1, 2, 3
STATUS_NAMES = ("ok", "torque not finite", "state not finite", "bound exceeded")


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


def check_options(t_final: float, dt_control: float, substeps: int, bound: float) -> int:
    """The number of samples after t = 0, or ValueError naming the option that is wrong."""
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


__all__ = [
    "BOUND_EXCEEDED",
    "OK",
    "STATE_NOT_FINITE",
    "STATUS_NAMES",
    "TORQUE_NOT_FINITE",
    "check_options",
    "divergence_message",
]
