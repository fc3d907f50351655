"""Hand-written loops for the closed-form SCARA: computed torque or the robust law with online ρ.

The same arithmetic as ``simulate(Plant(ScaraArm(...)), RobustInverseDynamics(...), quintic,
...)`` written by hand: one numba function with its buffers allocated once, and the same loop
in plain NumPy. The reference is evaluated beforehand (refs : (3, T, 4)), as robustarm does.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _terms(p, q, dq, B, n_out):
    a1, a2, l1, l2, m1, m2, m3, m4 = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    I1, I2, I3, I4, g, mp = p[8], p[9], p[10], p[11], p[16], p[17]
    M = m3 + m4 + mp
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    b22 = I2 + m2 * l2**2 + M * a2**2 + I3 + I4
    b12 = b22 + (m2 * l2 + M * a2) * a1 * c2
    b11 = I1 + m1 * l1**2 + b22 + (m2 + M) * a1**2 + 2 * (m2 * l2 + M * a2) * a1 * c2
    B[:, :] = 0.0
    B[0, 0], B[0, 1], B[1, 0], B[1, 1], B[2, 2] = b11, b12, b12, b22, M
    B[0, 3] = B[1, 3] = B[3, 0] = B[3, 1] = B[3, 3] = I4
    h = -(m2 * l2 + M * a2) * a1 * s2
    n_out[0] = h * dq[1] * dq[0] + h * (dq[0] + dq[1]) * dq[1]
    n_out[1] = -h * dq[0] * dq[0]
    n_out[2] = M * g
    n_out[3] = 0.0


@numba.njit(cache=True)
def _solve_spd(B, r, L, out):
    n = r.shape[0]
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
        s = r[i]
        for k in range(i):
            s -= L[i, k] * out[k]
        out[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= L[k, i] * out[k]
        out[i] = s / L[i, i]


@numba.njit(cache=True)
def _accel(p, q, dq, u, B, nb, L, r, out):
    _terms(p, q, dq, B, nb)
    for i in range(4):
        r[i] = u[i] - nb[i]
    _solve_spd(B, r, L, out)


@numba.njit(cache=True)
def _loop(plant, model, Kp, Kd, Q, rate, robust, refs, dt, q_log, tau_log):
    n = 4
    steps = refs.shape[1] - 1
    B, L, Bh = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    nb, nh, r, a = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    x, xs, ks = np.zeros(2 * n), np.zeros(2 * n), np.zeros((4, 2 * n))
    xi, Qxi, y, w, u = np.zeros(2 * n), np.zeros(2 * n), np.zeros(n), np.zeros(n), np.zeros(n)
    rho = 0.0
    for k in range(steps + 1):
        qd, dqd, ddqd = refs[0, k], refs[1, k], refs[2, k]
        for i in range(n):
            xi[i] = qd[i] - x[i]
            xi[n + i] = dqd[i] - x[n + i]
        for i in range(n):
            y[i] = ddqd[i] + Kd[i] * xi[n + i] + Kp[i] * xi[i]
        _terms(model, x[:n], x[n:], Bh, nh)
        if robust:
            for i in range(2 * n):
                s = 0.0
                for j in range(2 * n):
                    s += Q[i, j] * xi[j]
                Qxi[i] = s
            zn = 0.0
            for i in range(n):
                zn += Qxi[n + i] ** 2
            zn = np.sqrt(zn)
            for i in range(n):
                w[i] = rho * Qxi[n + i] / zn if zn > 0 else 0.0
            for i in range(n):
                s = nh[i]
                for j in range(n):
                    s += Bh[i, j] * (y[j] + w[j])
                u[i] = s
            _accel(plant, x[:n], x[n:], u, B, nb, L, r, a)
            vdot = 0.0
            for i in range(n):
                vdot += xi[n + i] * Qxi[i] + (ddqd[i] - a[i]) * Qxi[n + i]
            if 2 * vdot > 0 and k > 0:
                rho += rate * dt
            for i in range(n):
                y[i] += rho * Qxi[n + i] / zn if zn > 0 else 0.0
        for i in range(n):
            s = nh[i]
            for j in range(n):
                s += Bh[i, j] * y[j]
            u[i] = s
        for i in range(n):
            q_log[k, i] = x[i]
            tau_log[k, i] = u[i]
        if k == steps:
            break
        for stage in range(4):
            c = 0.0 if stage == 0 else (dt if stage == 3 else 0.5 * dt)
            for i in range(2 * n):
                xs[i] = x[i] + c * ks[stage - 1, i] if stage > 0 else x[i]
            for i in range(n):
                ks[stage, i] = xs[n + i]
            _accel(plant, xs[:n], xs[n:], u, B, nb, L, r, ks[stage, n:])
        for i in range(2 * n):
            x[i] = x[i] + (dt / 6.0) * (ks[0, i] + 2 * ks[1, i] + 2 * ks[2, i] + ks[3, i])


def run_numba(plant, model, kp, kd, Q, rate, robust, refs, dt):
    """The hand-written loop compiled: q (T, 4), τ (T, 4)."""
    T = refs.shape[1]
    q_log, tau_log = np.empty((T, 4)), np.empty((T, 4))
    _loop(plant, model, np.asarray(kp, float), np.asarray(kd, float), Q, rate, robust, refs, dt,
          q_log, tau_log)  # fmt: skip
    return q_log, tau_log


def run_numpy(plant, model, kp, kd, Q, rate, robust, refs, dt):
    """The same loop in plain NumPy (4-vectors, 4×4 matrices, np.linalg.solve)."""
    n = 4
    Kp, Kd = np.diag(kp), np.diag(kd)
    T = refs.shape[1]
    q_log, tau_log = np.empty((T, n)), np.empty((T, n))
    B, nb = np.zeros((n, n)), np.zeros(n)

    def terms(p, q, dq):
        _terms.py_func(p, q, dq, B, nb)
        return B.copy(), nb.copy()

    def accel(q, dq, u):
        Bp, n_p = terms(plant, q, dq)
        return np.linalg.solve(Bp, u - n_p)

    x = np.zeros(2 * n)
    rho = 0.0
    for k in range(T):
        qd, dqd, ddqd = refs[0, k], refs[1, k], refs[2, k]
        q, dq = x[:n], x[n:]
        e, de = qd - q, dqd - dq
        y = ddqd + Kd @ de + Kp @ e
        Bh, nh = terms(model, q, dq)
        if robust:
            xi = np.concatenate([e, de])
            Qxi = Q @ xi
            z = Qxi[n:]
            zn = np.linalg.norm(z)
            w = rho * z / zn if zn > 0 else np.zeros(n)
            a = accel(q, dq, Bh @ (y + w) + nh)
            if 2 * np.concatenate([de, ddqd - a]) @ Qxi > 0 and k > 0:
                rho += rate * dt
            y = y + (rho * z / zn if zn > 0 else np.zeros(n))
        u = Bh @ y + nh
        q_log[k], tau_log[k] = q, u
        if k == T - 1:
            break

        def f(x, u=u):
            return np.concatenate([x[n:], accel(x[:n], x[n:], u)])

        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    return q_log, tau_log
