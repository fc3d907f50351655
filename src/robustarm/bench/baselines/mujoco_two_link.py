"""A peer: the seed's two-link arm in MuJoCo, computed torque in a Python loop, RK4 at 1 kHz.

Needs ``mujoco`` (PyPI). The arm is written as MJCF with the seed's masses and inertias (links
of 1 m, 50 kg, 10 kg·m² about the centre of mass at 0.5 m, gravity along −y of the plane).
"""

from __future__ import annotations

import mujoco
import numpy as np

_XML = """
<mujoco>
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"/>
  <worldbody>
    <body name="link1">
      <joint name="j1" type="hinge" axis="0 0 1" damping="0"/>
      <inertial pos="0.5 0 0" mass="50" diaginertia="5 5 10"/>
      <body name="link2" pos="1 0 0">
        <joint name="j2" type="hinge" axis="0 0 1" damping="0"/>
        <inertial pos="0.5 0 0" mass="50" diaginertia="5 5 10"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j1"/>
    <motor joint="j2"/>
  </actuator>
</mujoco>
"""


def version() -> str:
    return str(mujoco.__version__)


def run(t_final: float) -> np.ndarray:
    """Computed torque (exact model) on the seed's references; returns q (T, 2)."""
    model = mujoco.MjModel.from_xml_string(_XML)
    data = mujoco.MjData(model)
    steps = round(t_final / model.opt.timestep)
    kp, kd = np.array([49.0, 68.0]), np.array([15.0, 28.0])
    A, w = np.array([0.5, 0.25]), np.array([np.pi / 2, np.pi])
    start = np.array([np.pi / 4, np.pi / 2])
    M = np.zeros((2, 2))
    q_log = np.empty((steps + 1, 2))
    for k in range(steps + 1):
        t = k * model.opt.timestep
        qd = start + A - A * np.cos(w * t)
        dqd = A * w * np.sin(w * t)
        ddqd = A * w**2 * np.cos(w * t)
        mujoco.mj_forward(model, data)
        if hasattr(data, "qM"):  # MuJoCo 3
            mujoco.mj_fullM(model, M, data.qM)
        else:  # MuJoCo 4
            mujoco.mj_fullM(model, data, M)
        y = ddqd + kd * (dqd - data.qvel) + kp * (qd - data.qpos)
        data.ctrl[:] = M @ y + data.qfrc_bias
        q_log[k] = data.qpos
        if k < steps:
            mujoco.mj_step(model, data)
    return q_log
