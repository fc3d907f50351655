"""Tracking metrics. Every function reduces over the time axis (-2 for (..., T, n) series), so
the same code serves one run (T, n) and a batch (B, T, n)."""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.kernels import kernel
from robustarm.types import Array, Mask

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

PER_JOINT = {  # metric: "error" (the joint's unit) or "torque" (N·m, or N for a prismatic joint)
    "rms_error": "error",
    "max_error": "error",
    "late_rms_error": "error",
    "late_max_error": "error",
    "final_error": "error",
    "max_torque": "torque",
    "torque_total_variation": "torque",
}
SCALAR_UNITS = {
    "settling_time": "s",
    "t_final": "s",
    "control_effort": "(N·m)²·s, or N²·s for prismatic joints",
    "rho_final": "rad/s²",  # ρ bounds ‖w‖, an acceleration (joint units/s²)
}


def metric_unit(name: str, joint_units: tuple[str, ...] | list[str]) -> str:
    """The SI unit of metric ``name`` for joints in ``joint_units`` ("rad" or "m" each): one
    unit where every joint shares it, else one per joint ("rad, rad, m, rad"); "" if unitless."""
    kind = PER_JOINT.get(name)
    if kind is None:
        return SCALAR_UNITS.get(name, "")
    units = list(joint_units) or ["rad"]
    if kind == "torque":
        units = ["N" if u == "m" else "N·m" for u in units]
    return units[0] if len(set(units)) == 1 else ", ".join(units)


def late_window(t: Array, fraction: float = 0.5) -> Mask:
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


# -- metrics while the run goes ----------------------------------------------------------------
# A batch keeps, per run, an accumulator (RUNNING_ROWS, n) that the compiled loop updates at
# every sample (running sums and maxima, the last sample outside the settling band), so no
# full-rate series is stored; finish_running_metrics turns it into the metrics above.
ACC_SUM_SQ, ACC_MAX, ACC_LATE_SUM_SQ, ACC_LATE_MAX, ACC_FINAL = 0, 1, 2, 3, 4
ACC_MAX_TAU, ACC_TV, ACC_EFFORT, ACC_LATE_COUNT, ACC_LAST_OUT = 5, 6, 7, 8, 9
ACC_SATURATED = 10  # samples at which the drives' limits changed the command, per joint
RUNNING_ROWS = 11  # rows; the scalars (effort, late count, last index outside) sit in column 0


@kernel
def accumulate_sample(
    acc: Array,
    k: int,
    t: float,
    t_prev: float,
    late: bool,
    q_d: Array,
    q: Array,
    tau: Array,
    tau_prev: Array,
    tolerance: float,
) -> None:
    """Add sample k (time t, the previous at t_prev) to the accumulator acc (RUNNING_ROWS, n):
    the running form of :func:`tracking_metrics` (e = q_d − q; τ_{k−1} held over
    [t_{k−1}, t_k) for the effort). tau_prev (n,) holds τ_{k−1} and is overwritten with τ_k."""
    n = q.shape[0]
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
            acc[ACC_EFFORT, 0] += tau_prev[i] ** 2 * (t - t_prev)
        tau_prev[i] = tau[i]
        outside = outside or a > tolerance
    if late:
        acc[ACC_LATE_COUNT, 0] += 1.0
    if outside:
        acc[ACC_LAST_OUT, 0] = k
    elif k == 0:
        acc[ACC_LAST_OUT, 0] = -1.0


def finish_running_metrics(
    acc: Array, samples: Array, dt_control: float, *, complete: Array
) -> dict[str, Array]:
    """The metrics of :func:`tracking_metrics` from running accumulators.

    acc : (..., RUNNING_ROWS, n); samples : (...) samples each run made; complete : (...) bool,
    False for a run that stopped early (diverged). The late window is the last part of the
    *planned* run, so for an incomplete run the late metrics are NaN (:func:`tracking_metrics`
    on its stored samples would take the last part of what was run instead).
    """
    acc = np.asarray(acc, dtype=float)
    T = np.asarray(samples, dtype=float)[..., None]
    late_count = acc[..., ACC_LATE_COUNT, :1]
    nan_if_incomplete = np.where(np.asarray(complete)[..., None], 1.0, np.nan)
    last_out = acc[..., ACC_LAST_OUT, 0]
    samples_i = np.asarray(samples)
    settled = np.minimum(last_out + 1, samples_i - 1) * dt_control
    with np.errstate(invalid="ignore", divide="ignore"):
        return {
            "rms_error": np.sqrt(acc[..., ACC_SUM_SQ, :] / T),
            "max_error": acc[..., ACC_MAX, :].copy(),
            "late_rms_error": np.sqrt(acc[..., ACC_LATE_SUM_SQ, :] / late_count)
            * nan_if_incomplete,
            "late_max_error": acc[..., ACC_LATE_MAX, :] * nan_if_incomplete,
            "final_error": acc[..., ACC_FINAL, :].copy(),
            "max_torque": acc[..., ACC_MAX_TAU, :].copy(),
            "torque_total_variation": acc[..., ACC_TV, :].copy(),
            "control_effort": acc[..., ACC_EFFORT, 0].copy(),
            "settling_time": np.where(last_out == samples_i - 1, np.nan, settled),
        }
