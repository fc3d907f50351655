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
        mujoco = _import_mujoco()
        from robustarm.models.tree.mjcf import tree_mjcf

        xml = tree_mjcf(tree_model, damping=damping, frictionloss=frictionloss,
                        armature=armature)  # fmt: skip
        model = _compiled(mujoco, xml, "its compiler")
        return cls(xml, model, mujoco.MjData(model))

    @classmethod
    def from_urdf(
        cls, path: str, tree_model: Any, *, balance: bool = False, damping: Any = (),
        frictionloss: Any = (), armature: Any = (),
    ) -> MujocoEngine:  # fmt: skip
        """The engine of the URDF at ``path`` as MuJoCo's own URDF parser and compiler read it
        (``plant.mujoco.source = "urdf"``); ``tree_model`` the plant robustarm built from the
        same file, whose joints (names, order), gravity and armature it must match. MuJoCo's
        joint limits are off and contacts disabled, as in robustarm's plant; damping, friction
        loss and armature are set per joint as for the tree's MJCF. ConfigError where MuJoCo
        cannot read it or reads other joints."""
        mujoco = _import_mujoco()
        from robustarm.models.tree.mjcf import joint_values, urdf_for_mujoco
        from robustarm.models.tree.physics import check_urdf_source

        checked = check_urdf_source(path, inconsistent="balance" if balance else "refuse")
        xml = urdf_for_mujoco(checked.xml, balance=balance)
        model = _compiled(mujoco, xml, "its URDF parser")
        names = tuple(model.joint(i).name for i in range(model.njnt))
        if model.nq != model.nv or names != tuple(tree_model.joint_names):
            raise ConfigError(
                f"plant.mujoco.source = 'urdf': MuJoCo reads the joints {list(names)} from "
                f"{path}, robustarm's plant has {list(tree_model.joint_names)} (locked joints?): "
                "use source = 'tree'"
            )
        n = int(model.nv)
        per_joint = joint_values(n, damping=damping, frictionloss=frictionloss, armature=armature)
        model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        model.opt.gravity[:] = np.asarray(tree_model.tree.gravity.linear)
        model.jnt_limited[:] = 0
        model.dof_damping[:] = per_joint["damping"]
        model.dof_frictionloss[:] = per_joint["frictionloss"]
        model.dof_armature[:] = np.asarray(per_joint["armature"]) + np.asarray(
            tree_model.tree.armature
        )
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


def _import_mujoco() -> Any:
    try:
        import mujoco
    except ImportError:
        raise ConfigError(
            "plant.engine = 'mujoco' needs the mujoco package: .venv/bin/pip install "
            "'.[mujoco]' (or pip install mujoco)"
        ) from None
    return mujoco


def _compiled(mujoco: Any, xml: str, reader: str) -> Any:
    """MuJoCo's model of ``xml``, or ConfigError with MuJoCo's one-line reason."""
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as error:  # MuJoCo refused it: its one-line reason
        first = str(error).strip().splitlines()[0] if str(error).strip() else "refused"
        said = f"plant.engine = 'mujoco': MuJoCo ({reader}) refuses it: {first}"
        raise ConfigError(said) from None


__all__ = ["MujocoEngine"]
