"""Simulated logs for testing identification: an arm tracking a trajectory, then the faults of a
real robot's log put in (the ones measured on a 7-joint arm's log, issue #14).

:func:`sampled_log` evaluates the inverse dynamics along the trajectory (exact data);
:func:`tracking_log` runs the closed loop (computed torque on the plant's own model, so the
arm follows the exciting trajectory closely) and logs the true q, q̇ and the applied τ;
:func:`realistic` turns a clean log into one that looks real: records that repeat the previous
one exactly, time stamps that jitter, skipped ticks, a torque from the previous tick, sensor
noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.control import ComputedTorque
from robustarm.models.base import Model
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.trajectories import Trajectory
from robustarm.types import Array
from robustarm.workflows.identify.data import Log


def tracking_log(plant: Model, trajectory: Trajectory, t_final: float, *, dt: float = 1e-3) -> Log:
    """The plant tracking ``trajectory`` under computed torque with its own model (K_P = 100,
    K_D = 20 per joint), from the trajectory's start; every tick logged, true state."""
    n = plant.n
    controller = ComputedTorque(plant, np.full(n, 100.0), np.full(n, 20.0))
    start = trajectory(0.0)
    result = simulate(
        Plant(plant), controller, trajectory, t_final=t_final, dt_control=dt,
        q0=np.asarray(start.q), dq0=np.asarray(start.dq), engine="reference",
    )  # fmt: skip
    if result.diverged:
        raise RuntimeError(result.message)
    return Log(result.t, result.q, result.dq, result.tau, "simulated")


def sampled_log(plant: Model, trajectory: Trajectory, t_final: float, *, dt: float = 1e-3) -> Log:
    """The plant following ``trajectory`` exactly: τ = B q̈ + n(q, q̇) at every tick (an ideal
    torque sensor on a perfectly tracked trajectory; no simulation needed)."""
    from robustarm.models.base import inverse_dynamics

    t = np.arange(round(t_final / dt) + 1) * dt
    ref = trajectory(t)
    tau = inverse_dynamics(plant, ref.q, ref.dq, ref.ddq)
    return Log(t, np.asarray(ref.q), np.asarray(ref.dq), np.asarray(tau), "sampled")


@dataclass(frozen=True)
class Faults:
    """What :func:`realistic` puts into a log.

    repeat : fraction of records repeated exactly (a stale record re-sent with a new stamp);
    jitter : time stamps moved by up to ± this [s]; skip : fraction of ticks missing, in bursts
    of 1–``burst`` ticks; late : fraction of records whose torque is the previous tick's;
    noise_q, noise_dq, noise_tau : Gaussian sensor noise std, scalars or (n,).
    """

    repeat: float = 0.06
    jitter: float = 3e-4
    skip: float = 0.02
    burst: int = 7
    late: float = 0.05
    noise_q: float | tuple[float, ...] = 1e-4
    noise_dq: float | tuple[float, ...] = 2e-3
    noise_tau: float | tuple[float, ...] = 0.3


def realistic(log: Log, faults: Faults, rng: np.random.Generator) -> Log:
    """``log`` (uniform ticks, exact values) with ``faults`` put in."""
    T, _n = log.q.shape
    keep = np.ones(T, dtype=bool)
    starts = np.flatnonzero(rng.random(T) < faults.skip / ((1 + faults.burst) / 2))
    for k in starts:
        keep[k : k + rng.integers(1, faults.burst + 1)] = False
    keep[[0, -1]] = True
    t, q, dq, tau = log.t[keep], log.q[keep], log.dq, log.tau.copy()
    late = np.flatnonzero(rng.random(T) < faults.late)
    late = late[late > 0]
    tau[late] = log.tau[late - 1]
    tau, dq = tau[keep], dq[keep] if dq is not None else None

    def noisy(x: Array, std: float | tuple[float, ...]) -> Array:
        return x + rng.standard_normal(x.shape) * np.asarray(std, dtype=float)

    q, tau = noisy(q, faults.noise_q), noisy(tau, faults.noise_tau)
    dq = noisy(dq, faults.noise_dq) if dq is not None else None
    t = t + rng.uniform(-faults.jitter, faults.jitter, t.size)
    t = np.maximum.accumulate(t)  # a jitter never reorders the records
    # Exact repeats: record k + 1 re-sends record k's values under a later stamp.
    index = np.arange(t.size)
    rep = np.flatnonzero(rng.random(t.size) < faults.repeat)
    rep = rep[rep < t.size - 1]
    source = index.copy()
    source[rep + 1] = rep
    q, tau = q[source], tau[source]
    dq = dq[source] if dq is not None else None
    return Log(t, q, dq, tau, log.source + " (made to look real)")
