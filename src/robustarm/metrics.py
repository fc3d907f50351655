"""Tracking metrics. Every function reduces over the time axis (-2 for (..., T, n) series), so
the same code serves one run (T, n) and a batch (B, T, n)."""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.models.base import Array

METRIC_NAMES = (
    "rms_error",
    "max_error",
    "late_rms_error",
    "late_max_error",
    "final_error",
    "max_torque",
    "torque_total_variation",
    "control_effort",
    "settling_time",
)

SETTLING_TOLERANCE = 0.01  # rad: the error band for "converged"


def late_window(t: Array, fraction: float = 0.5) -> Array:
    """Boolean mask of the samples in the last ``fraction`` of the run : (T,)."""
    return t >= t[0] + (1 - fraction) * (t[-1] - t[0])


def settling_time(t: Array, e: Array, tolerance: float = SETTLING_TOLERANCE) -> Array:
    """The time [s] from which max_i |e_i| stays within ``tolerance`` to the end : (...).

    NaN where the error is outside the band at the last sample.
    """
    outside = np.asarray((np.abs(e) > tolerance).any(axis=-1))  # (..., T)
    T = outside.shape[-1]
    # Index of the last sample outside the band (−1 if none); settled from the next one.
    last_out = T - 1 - np.argmax(outside[..., ::-1], axis=-1)
    last_out = np.where(outside.any(axis=-1), last_out, -1)
    settled = np.minimum(last_out + 1, T - 1)
    return np.where(last_out == T - 1, np.nan, t[settled])


def tracking_metrics(
    t: Array, e: Array, tau: Array, *, late_fraction: float = 0.5
) -> dict[str, Array]:
    """Per-joint error and torque metrics of a run.

    t : (T,) sample times [s]; e : (..., T, n) position error q_d − q; tau : (..., T, n) the
    held torques. Returns per-joint arrays (..., n) — RMS and max |e| over the run and over the
    late window, final |e|, max |u|, the total variation Σ|u_{k+1} − u_k| (a chattering index)
    — the control effort ∫‖u‖² dt (...) with the torque held over each sample period, and the
    settling time into ±:data:`SETTLING_TOLERANCE` rad (...).
    """
    late = late_window(t, late_fraction)
    abs_e = np.abs(e)
    dt = np.diff(t, append=t[-1])  # torque k is held over [t_k, t_{k+1}); last sample: 0
    return {
        "rms_error": np.sqrt(np.mean(e**2, axis=-2)),
        "max_error": abs_e.max(axis=-2),
        "late_rms_error": np.sqrt(np.mean(e[..., late, :] ** 2, axis=-2)),
        "late_max_error": abs_e[..., late, :].max(axis=-2),
        "final_error": abs_e[..., -1, :],
        "max_torque": np.abs(tau).max(axis=-2),
        "torque_total_variation": np.abs(np.diff(tau, axis=-2)).sum(axis=-2),
        "control_effort": np.einsum("...tn,t->...", tau**2, dt),
        "settling_time": settling_time(t, e),
    }


def to_json(metrics: dict[str, Any]) -> dict[str, Any]:
    """Metrics as plain Python lists and floats (for metrics.json)."""
    out: dict[str, Any] = {}
    for key, value in metrics.items():
        value = value.tolist() if isinstance(value, np.ndarray) else value
        # JSON has no NaN: a quantity that does not exist (never settled) is null.
        out[key] = None if isinstance(value, float) and np.isnan(value) else value
    return out
