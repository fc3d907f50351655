"""Hand-written loops for the two-link arm: computed torque or the robust law with online ρ.

Same arithmetic as ``simulate(Plant(TwoLinkArm(...)), RobustInverseDynamics(..., AdaptiveRho(K)),
seed_reference(), ...)``: the seed's references, the controller's model B̂, n̂ (eq. 2.69), the
V̇ from the plant's acceleration under the tentative torque, RK4 with the torque held. Written
with scalars (numba) or small arrays (NumPy); each returns the logged q (T, 2) and τ (T, 2).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True)
def _b_c_g(p, q1, q2, dq1, dq2):
    a1, a2, l1, l2, m1, m2, I1, I2 = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    kr1, kr2, mm2, Im1, Im2, g, mp = p[8], p[9], p[11], p[12], p[13], p[14], p[15]
    c2, s2 = math.cos(q2), math.sin(q2)
    b11 = I1 + m1 * l1**2 + kr1**2 * Im1 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    b11 = b11 + Im2 + mm2 * a1**2 + mp * (a1**2 + a2**2 + 2 * a1 * a2 * c2)
    b12 = I2 + m2 * (l2**2 + a1 * l2 * c2) + kr2 * Im2 + mp * (a2**2 + a1 * a2 * c2)
    b22 = I2 + m2 * l2**2 + kr2**2 * Im2 + mp * a2**2
    h = -(m2 * l2 + mp * a2) * a1 * s2
    c1, c12 = math.cos(q1), math.cos(q1 + q2)
    g2 = (m2 * l2 + mp * a2) * g * c12
    g1 = (m1 * l1 + mm2 * a1 + m2 * a1 + mp * a1) * g * c1 + g2
    n1 = h * dq2 * dq1 + h * (dq1 + dq2) * dq2 + g1
    n2 = -h * dq1 * dq1 + g2
    return b11, b12, b22, n1, n2


@numba.njit(cache=True)
def _accel(p, q1, q2, dq1, dq2, u1, u2):
    b11, b12, b22, n1, n2 = _b_c_g(p, q1, q2, dq1, dq2)
    r1, r2 = u1 - n1, u2 - n2
    det = b11 * b22 - b12 * b12
    return (b22 * r1 - b12 * r2) / det, (b11 * r2 - b12 * r1) / det


@numba.njit(cache=True)
def _loop(plant, model, kp, kd, Q, rate, robust, steps, dt, q_log, tau_log):
    _b_c_g_ = _b_c_g
    accel = _accel
    q1 = q2 = dq1 = dq2 = 0.0
    rho = 0.0
    h = dt
    for k in range(steps + 1):
        t = k * dt
        # the seed's references (raised cosines)
        qd1 = math.pi / 4 + 0.5 - 0.5 * math.cos(math.pi / 2 * t)
        qd2 = math.pi / 2 + 0.25 - 0.25 * math.cos(math.pi * t)
        dqd1 = 0.5 * math.pi / 2 * math.sin(math.pi / 2 * t)
        dqd2 = 0.25 * math.pi * math.sin(math.pi * t)
        ddqd1 = 0.5 * (math.pi / 2) ** 2 * math.cos(math.pi / 2 * t)
        ddqd2 = 0.25 * math.pi**2 * math.cos(math.pi * t)
        e1, e2, de1, de2 = qd1 - q1, qd2 - q2, dqd1 - dq1, dqd2 - dq2
        y1 = ddqd1 + kd[0] * de1 + kp[0] * e1
        y2 = ddqd2 + kd[1] * de2 + kp[1] * e2
        bh11, bh12, bh22, nh1, nh2 = _b_c_g_(model, q1, q2, dq1, dq2)
        if robust:
            xi = (e1, e2, de1, de2)
            Qxi = [0.0, 0.0, 0.0, 0.0]
            for i in range(4):
                Qxi[i] = Q[i, 0] * xi[0] + Q[i, 1] * xi[1] + Q[i, 2] * xi[2] + Q[i, 3] * xi[3]
            z1, z2 = Qxi[2], Qxi[3]
            zn = math.sqrt(z1 * z1 + z2 * z2)
            w1 = rho * z1 / zn if zn > 0 else 0.0
            w2 = rho * z2 / zn if zn > 0 else 0.0
            u1 = bh11 * (y1 + w1) + bh12 * (y2 + w2) + nh1
            u2 = bh12 * (y1 + w1) + bh22 * (y2 + w2) + nh2
            a1, a2 = accel(plant, q1, q2, dq1, dq2, u1, u2)
            vdot = 2 * (de1 * Qxi[0] + de2 * Qxi[1] + (ddqd1 - a1) * z1 + (ddqd2 - a2) * z2)
            if vdot > 0 and k > 0:
                rho += rate * dt
            w1 = rho * z1 / zn if zn > 0 else 0.0
            w2 = rho * z2 / zn if zn > 0 else 0.0
            y1, y2 = y1 + w1, y2 + w2
        u1 = bh11 * y1 + bh12 * y2 + nh1
        u2 = bh12 * y1 + bh22 * y2 + nh2
        q_log[k, 0], q_log[k, 1] = q1, q2
        tau_log[k, 0], tau_log[k, 1] = u1, u2
        if k == steps:
            break
        # RK4, torque held
        k1a, k1b = accel(plant, q1, q2, dq1, dq2, u1, u2)
        k1q1, k1q2 = dq1, dq2
        k2a, k2b = accel(plant, q1 + 0.5 * h * k1q1, q2 + 0.5 * h * k1q2,
                         dq1 + 0.5 * h * k1a, dq2 + 0.5 * h * k1b, u1, u2)  # fmt: skip
        k2q1, k2q2 = dq1 + 0.5 * h * k1a, dq2 + 0.5 * h * k1b
        k3a, k3b = accel(plant, q1 + 0.5 * h * k2q1, q2 + 0.5 * h * k2q2,
                         dq1 + 0.5 * h * k2a, dq2 + 0.5 * h * k2b, u1, u2)  # fmt: skip
        k3q1, k3q2 = dq1 + 0.5 * h * k2a, dq2 + 0.5 * h * k2b
        k4a, k4b = accel(plant, q1 + h * k3q1, q2 + h * k3q2, dq1 + h * k3a, dq2 + h * k3b, u1, u2)
        k4q1, k4q2 = dq1 + h * k3a, dq2 + h * k3b
        q1 = q1 + (h / 6.0) * (k1q1 + 2 * k2q1 + 2 * k3q1 + k4q1)
        q2 = q2 + (h / 6.0) * (k1q2 + 2 * k2q2 + 2 * k3q2 + k4q2)
        dq1 = dq1 + (h / 6.0) * (k1a + 2 * k2a + 2 * k3a + k4a)
        dq2 = dq2 + (h / 6.0) * (k1b + 2 * k2b + 2 * k3b + k4b)


def run_numba(plant, model, kp, kd, Q, rate, robust, steps, dt):
    """The hand-written loop compiled: returns q (T, 2), τ (T, 2)."""
    q_log, tau_log = np.empty((steps + 1, 2)), np.empty((steps + 1, 2))
    _loop(plant, model, np.asarray(kp, float), np.asarray(kd, float), Q, rate, robust,
              steps, dt, q_log, tau_log)  # fmt: skip
    return q_log, tau_log


def _mass_bias_numpy(p, q, dq):
    b11, b12, b22, n1, n2 = _b_c_g.py_func(p, q[0], q[1], dq[0], dq[1])
    return np.array([[b11, b12], [b12, b22]]), np.array([n1, n2])


def run_numpy(plant, model, kp, kd, Q, rate, robust, steps, dt):
    """The same loop in plain NumPy (2-vectors, 2×2 matrices, np.linalg.solve)."""
    Kp, Kd = np.diag(kp), np.diag(kd)
    A = np.array([0.5, 0.25])
    w_ = np.array([np.pi / 2, np.pi])
    start = np.array([np.pi / 4, np.pi / 2])
    q, dq = np.zeros(2), np.zeros(2)
    rho = 0.0
    q_log, tau_log = np.empty((steps + 1, 2)), np.empty((steps + 1, 2))

    def accel(q, dq, u):
        B, n = _mass_bias_numpy(plant, q, dq)
        return np.linalg.solve(B, u - n)

    for k in range(steps + 1):
        t = k * dt
        qd = start + A - A * np.cos(w_ * t)
        dqd = A * w_ * np.sin(w_ * t)
        ddqd = A * w_**2 * np.cos(w_ * t)
        e, de = qd - q, dqd - dq
        y = ddqd + Kd @ de + Kp @ e
        Bh, nh = _mass_bias_numpy(model, q, dq)
        if robust:
            xi = np.concatenate([e, de])
            Qxi = Q @ xi
            z = Qxi[2:]
            zn = np.linalg.norm(z)
            w = rho * z / zn if zn > 0 else np.zeros(2)
            a = accel(q, dq, Bh @ (y + w) + nh)
            vdot = 2 * np.concatenate([de, ddqd - a]) @ Qxi
            if vdot > 0 and k > 0:
                rho += rate * dt
            w = rho * z / zn if zn > 0 else np.zeros(2)
            y = y + w
        u = Bh @ y + nh
        q_log[k], tau_log[k] = q, u
        if k == steps:
            break
        x = np.concatenate([q, dq])

        def f(x, u=u):
            return np.concatenate([x[2:], accel(x[:2], x[2:], u)])

        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        q, dq = x[:2], x[2:]
    return q_log, tau_log


@numba.njit(cache=True, parallel=True)
def _batch(plants, model, kp, kd, Q, rate, robust, steps, dt, final_q):
    for b in numba.prange(plants.shape[0]):
        q_log, tau_log = np.empty((steps + 1, 2)), np.empty((steps + 1, 2))
        _loop(plants[b], model, kp, kd, Q, rate, robust, steps, dt, q_log, tau_log)
        final_q[b] = q_log[steps, 0]


def run_batch(plants, model, kp, kd, Q, rate, robust, steps, dt):
    """The hand-written loop over a batch of plants (B, 16) in a numba prange."""
    final_q = np.empty(plants.shape[0])
    _batch(np.ascontiguousarray(plants), model, np.asarray(kp, float), np.asarray(kd, float), Q,
           rate, robust, steps, dt, final_q)  # fmt: skip
    return final_q
