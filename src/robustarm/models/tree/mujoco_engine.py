"""MuJoCo as the plant: the arm compiled by MuJoCo and stepped by MuJoCo's own RK4.

:class:`MujocoEngine` holds the compiled model (from :func:`robustarm.models.tree.mjcf.tree_mjcf`,
the tree robustarm holds — a URDF's, the Panda's, the SCARA's — with joint damping, friction
loss and armature from the experiment). The simulator's reference loop drives it: over each
control period it writes the state and the held torque (plus the plant's disturbance, taken at
the start of each of MuJoCo's steps) as generalised forces and calls ``mj_step`` ``substeps``
times at T_s / substeps; the state it reads back is MuJoCo's. The privileged q̈ of the robust law
is MuJoCo's ``qacc`` after ``mj_forward`` at the sample's state.

Differences from robustarm's plant, by design: MuJoCo's RK4 holds ``qfrc_applied`` over each of
its steps (a time-varying disturbance is sampled at the start of each step, not at the RK4 stage
times), and damping, friction loss and armature are MuJoCo's (friction loss is a constraint
solved by MuJoCo's solver, not the F_s sgn(q̇) of eq. 2.48). With all three at zero the two
plants integrate the same equations with the same scheme (tested to 1e-6 rad over 10 s).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.resources import ConfigError
from robustarm.types import Array


@dataclass(frozen=True, eq=False)
class MujocoEngine:
    """A compiled MuJoCo model of the plant; ``xml`` its MJCF text."""

    xml: str
    model: Any = field(repr=False)
    _scratch: Any = field(repr=False, default=None)

    @classmethod
    def from_tree(
        cls, tree_model: Any, *, damping: Any = (), frictionloss: Any = (), armature: Any = ()
    ) -> MujocoEngine:
        """The engine of a PinocchioModel; ConfigError where MuJoCo cannot have it."""
        try:
            import mujoco
        except ImportError:
            raise ConfigError(
                "plant.engine = 'mujoco' needs the mujoco package: .venv/bin/pip install "
                "'.[mujoco]' (or pip install mujoco)"
            ) from None
        from robustarm.models.tree.mjcf import tree_mjcf

        xml = tree_mjcf(tree_model, damping=damping, frictionloss=frictionloss,
                        armature=armature)  # fmt: skip
        try:
            model = mujoco.MjModel.from_xml_string(xml)
        except ValueError as error:  # MuJoCo's compiler refused it: its one-line reason
            first = str(error).strip().splitlines()[0] if str(error).strip() else "refused"
            raise ConfigError(
                f"plant.engine = 'mujoco': MuJoCo does not compile it: {first}"
            ) from None
        return cls(xml, model, mujoco.MjData(model))

    @property
    def n(self) -> int:
        return int(self.model.nv)

    def new_run(self) -> Any:
        """A fresh MjData for one run (the engine itself keeps none of a run's state)."""
        import mujoco

        return mujoco.MjData(self.model)

    def advance(self, data: Any, x: Array, tau: Array, t: float, h: float, substeps: int,
                disturbance: Any = None) -> Array:  # fmt: skip
        """x = [q; q̇] after ``substeps`` MuJoCo RK4 steps of h [s] from t under the held τ."""
        import mujoco

        n = self.n
        self.model.opt.timestep = h
        data.qpos[:] = x[:n]
        data.qvel[:] = x[n:]
        for j in range(substeps):
            extra = None if disturbance is None else disturbance(t + j * h)
            data.qfrc_applied[:] = tau if extra is None else tau + extra
            mujoco.mj_step(self.model, data)
        out = np.empty(2 * n)
        out[:n], out[n:] = data.qpos, data.qvel
        return out

    def acceleration(self, q: Array, dq: Array, tau: Array) -> Array:
        """MuJoCo's q̈ at (q, q̇) under τ (its forward dynamics, damping and armature included)."""
        import mujoco

        data = self._scratch
        data.qpos[:] = q
        data.qvel[:] = dq
        data.qfrc_applied[:] = tau
        mujoco.mj_forward(self.model, data)
        return np.array(data.qacc)


__all__ = ["MujocoEngine"]
