"""τ = Y π for every model family, with friction and offset columns (eq. 2.48, 2.68).

Each family has its own inertial regressor (the two-link's eq. 2.71, the SCARA's closed form,
:func:`~robustarm.models.lagrange.regressor.chain_regressor`, Pinocchio's joint-torque
regressor with armature columns); :func:`friction_columns` is the one place where the joint
friction of eq. 2.48 (F_v q̇ + F_s sgn(q̇)) and a constant offset per joint become columns, so
that ``τ = [Y_inertial | Y_friction] [π; φ]`` holds for any of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robustarm.models.base import Model
from robustarm.types import Array


@dataclass(frozen=True)
class FrictionTerms:
    """Which friction and offset columns a regressor gets, per joint.

    viscous : F_v,i q̇_i; coulomb : F_s,i sgn(q̇_i), or F_s,i tanh(q̇_i / smooth) when
    ``smooth`` > 0 [rad/s] (a smooth Coulomb law: sgn is discontinuous at rest, where noisy
    velocities flip it); offset : a constant torque per joint (a sensor's bias).
    """

    viscous: bool = True
    coulomb: bool = True
    smooth: float = 0.0
    offset: bool = False

    def __post_init__(self) -> None:
        if not (np.isfinite(self.smooth) and self.smooth >= 0):
            raise ValueError(f"smooth = {self.smooth!r}: expected a velocity >= 0 [rad/s]")

    def kinds(self) -> tuple[str, ...]:
        """The column groups in order: "Fv", "Fs", "off" (those switched on)."""
        return tuple(
            name
            for name, on in (("Fv", self.viscous), ("Fs", self.coulomb), ("off", self.offset))
            if on
        )

    def names(self, n: int) -> tuple[str, ...]:
        """ "Fv_1", ..., "Fs_n", "off_n": kind by kind, joint by joint."""
        return tuple(f"{kind}_{i + 1}" for kind in self.kinds() for i in range(n))

    def sign(self, dq: Array) -> Array:
        """sgn(q̇), or tanh(q̇ / smooth)."""
        dq = np.asarray(dq, dtype=float)
        return np.tanh(dq / self.smooth) if self.smooth > 0 else np.sign(dq)

    def columns(self, dq: Array) -> Array:
        """Y_friction : (..., n, k n), each group diagonal (joint i's column acts on joint i)."""
        dq = np.asarray(dq, dtype=float)
        n = dq.shape[-1]
        values = {"Fv": dq, "Fs": self.sign(dq), "off": np.ones_like(dq)}
        eye = np.eye(n)
        blocks = [values[kind][..., :, None] * eye for kind in self.kinds()]
        if not blocks:
            return np.zeros((*dq.shape, 0))
        return np.concatenate(blocks, axis=-1)

    def values(self, viscous: tuple[float, ...], coulomb: tuple[float, ...], n: int) -> Array:
        """φ : the friction coefficients (and zero offsets) in :meth:`columns`' order."""
        full = {
            "Fv": np.asarray(viscous or (0.0,) * n, dtype=float),
            "Fs": np.asarray(coulomb or (0.0,) * n, dtype=float),
            "off": np.zeros(n),
        }
        return np.concatenate([full[kind] for kind in self.kinds()])


def augment(Y: Array, dq: Array, terms: FrictionTerms) -> Array:
    """[Y | Y_friction(q̇)] : (..., n, p + k n)."""
    Y = np.asarray(Y, dtype=float)
    F = terms.columns(dq)
    return np.concatenate([Y, F], axis=-1) if F.shape[-1] else Y


@dataclass(frozen=True)
class ModelRegressor:
    """A model's inertial regressor, its standard parameters and their names.

    regressor : Y(q, q̇, q̈) : (..., n, p) with Y π = B q̈ + C q̇ + g; pi : π (p,); names :
    one per column (e.g. "m_2·l_C2", "Izz_3", "panda_joint4.m").
    """

    n: int
    regressor: Callable[[Array, Array, Array], Array]
    pi: Array
    names: tuple[str, ...]

    def full(self, q: Array, dq: Array, ddq: Array, terms: FrictionTerms) -> Array:
        """[Y | Y_friction] for the friction and offset columns of ``terms``."""
        return augment(self.regressor(q, dq, ddq), dq, terms)


def model_regressor(model: Model) -> ModelRegressor:
    """The inertial regressor of any of robustarm's model families (friction apart)."""
    from robustarm.models.closed_form.scara import ScaraArm
    from robustarm.models.closed_form.two_link import TwoLinkArm
    from robustarm.models.lagrange import LagrangianChain

    if isinstance(model, TwoLinkArm):
        from robustarm.models.closed_form.two_link import PARAMETER_VECTOR_NAMES

        names: tuple[str, ...] = PARAMETER_VECTOR_NAMES
    elif isinstance(model, ScaraArm):
        from robustarm.models.closed_form import scara

        names = scara.PARAMETER_VECTOR_NAMES
    elif isinstance(model, LagrangianChain):
        from robustarm.models.lagrange.regressor import parameter_names

        names = parameter_names(model.n)
    else:
        from robustarm.models.tree.model import PinocchioModel

        if not isinstance(model, PinocchioModel):
            raise ValueError(f"{type(model).__name__}: no regressor for this kind of model")
        names = model.parameter_names
    regressor = getattr(model, "regressor")  # noqa: B009 (each family's own method)
    return ModelRegressor(model.n, regressor, np.asarray(model.parameter_vector()), names)


def friction_values(model: Model, terms: FrictionTerms) -> Array:
    """The model's own friction coefficients as φ (zeros where it has none)."""
    friction = getattr(model, "joint_friction", None)
    viscous = friction.viscous if friction is not None else ()
    coulomb = friction.coulomb if friction is not None else ()
    return terms.values(viscous, coulomb, model.n)
