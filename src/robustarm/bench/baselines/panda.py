"""A minimal hand-written Python loop around Pinocchio: computed torque on a tree.

The plant's q̈ by ``pin.aba`` (4 calls per RK4 step), the controller's torque by ``pin.rnea``
(one call per sample), the reference evaluated beforehand, q and τ logged: the least a Python
loop can do, and the yardstick for ``simulate``'s reference engine on Pinocchio models.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def run(tree, Kp, Kd, refs, dt):
    """tree: a ``pinocchio.Model``; refs (3, T, n). Returns q (T, n), τ (T, n)."""
    data = tree.createData()
    T, n = refs.shape[1], refs.shape[2]
    q_log, tau_log = np.empty((T, n)), np.empty((T, n))
    x = np.zeros(2 * n)
    h = dt
    for k in range(T):
        q, dq = x[:n], x[n:]
        qd, dqd, ddqd = refs[0, k], refs[1, k], refs[2, k]
        y = ddqd + Kd @ (dqd - dq) + Kp @ (qd - q)
        u = pin.rnea(tree, data, q, dq, y)
        q_log[k], tau_log[k] = q, u
        if k == T - 1:
            break
        k1 = np.concatenate([dq, pin.aba(tree, data, q, dq, u)])
        s = x + 0.5 * h * k1
        k2 = np.concatenate([s[n:], pin.aba(tree, data, s[:n], s[n:], u)])
        s = x + 0.5 * h * k2
        k3 = np.concatenate([s[n:], pin.aba(tree, data, s[:n], s[n:], u)])
        s = x + h * k3
        k4 = np.concatenate([s[n:], pin.aba(tree, data, s[:n], s[n:], u)])
        x = x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    return q_log, tau_log


def call_cost(tree, refs, calls: int = 2000) -> float:
    """Seconds per (4 aba + 1 rnea) at representative states: the Pinocchio calls of one tick."""
    import time

    data = tree.createData()
    n = refs.shape[2]
    rng = np.random.default_rng(0)
    qs = rng.uniform(-1, 1, size=(calls, n))
    dqs = rng.uniform(-1, 1, size=(calls, n))
    u = rng.uniform(-1, 1, size=n)
    start = time.perf_counter()
    for i in range(calls):
        q, dq = qs[i], dqs[i]
        for _ in range(4):
            pin.aba(tree, data, q, dq, u)
        pin.rnea(tree, data, q, dq, u)
    return (time.perf_counter() - start) / calls
