"""Packing: the plant and controller objects as the compiled loop sees them, or why it cannot.

A plant and a controller are *supported* when every part has a packed form the compiled loop
knows (:mod:`robustarm.fast.compiled`): closed-form models (:class:`~robustarm.models.TwoLinkArm`,
:class:`~robustarm.models.closed_form.scara.ScaraArm`) and Pinocchio trees of revolute and prismatic
joints (:class:`~robustarm.models.tree.model.PinocchioModel`, :mod:`robustarm.fast.rigid_body`)
with their friction, and the controllers
:class:`~robustarm.control.ComputedTorque`,
:class:`~robustarm.control.RobustInverseDynamics` (the three ρ laws with all their options, any
ε, every V̇ source) and
:class:`~robustarm.control.PDPlus` (its three gain kinds). Exact types are
required: a subclass may change the arithmetic, so it takes the reference loop.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from robustarm.control.base import Controller
from robustarm.models.base import Model
from robustarm.plant import Plant
from robustarm.types import Array

Engine = Literal["auto", "compiled", "reference"]
ENGINES: tuple[Engine, ...] = ("auto", "compiled", "reference")

# The codes of robustarm.fast.compiled, repeated here so that packing needs no numba.
TWO_LINK, SCARA, TREE = 0, 1, 2
CT, ROBUST, PD_PLUS = 0, 1, 2
RHO_FIXED, RHO_BOUND, RHO_ADAPTIVE = 0, 1, 2
GAIN_CONSTANT, GAIN_PROPORTIONAL, GAIN_DERIVATIVE = 0, 1, 2
OK, TORQUE_NOT_FINITE, STATE_NOT_FINITE, BOUND_EXCEEDED = 0, 1, 2, 3


@functools.cache
def numba_available() -> bool:
    """Whether numba can be imported (the compiled engine needs it)."""
    import importlib.util

    return importlib.util.find_spec("numba") is not None


def compiled_module() -> Any:
    """The compiled loop module (imported on first use: importing it imports numba)."""
    from robustarm.fast import compiled

    return compiled


# -- packing -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class PackedModel:
    """A model as the compiled loop sees it: kind, packed parameters theta (P,), friction."""

    kind: int
    theta: Array
    fv: Array
    fs: Array

    def spec(self, theta: Array | None = None) -> tuple[int, Array, Array, Array]:
        return (self.kind, self.theta if theta is None else theta, self.fv, self.fs)


def _friction_arrays(model: Any, n: int) -> tuple[Array, Array]:
    friction = model.joint_friction
    fv = np.array(friction.viscous, dtype=float) if friction.viscous else np.zeros(n)
    fs = np.array(friction.coulomb, dtype=float) if friction.coulomb else np.zeros(n)
    return fv, fs


def pack_model(model: Model) -> PackedModel | str:
    """The packed model, or why it has none."""
    from robustarm.models.closed_form.scara import ScaraArm
    from robustarm.models.closed_form.two_link import TwoLinkArm

    kind: int
    if type(model) is TwoLinkArm:
        kind, theta = TWO_LINK, model.theta
    elif type(model) is ScaraArm:
        kind, theta = SCARA, model.theta
    elif type(model).__name__ == "PinocchioModel":
        from robustarm.fast.tree_pack import pack_tree
        from robustarm.models.tree.model import PinocchioModel

        if type(model) is not PinocchioModel:
            return f"no compiled form of the model {type(model).__name__}"
        packed = pack_tree(model.tree)
        if isinstance(packed, str):
            return f"the Pinocchio tree: {packed}"
        kind, theta = TREE, packed
    else:
        return f"no compiled form of the model {type(model).__name__}"
    fv, fs = _friction_arrays(model, model.n)
    return PackedModel(kind, np.ascontiguousarray(theta, dtype=float), fv, fs)


@dataclass(frozen=True)
class PackedController:
    """A controller as the compiled loop sees it (see robustarm.fast.compiled.run_one)."""

    kind: int
    model: PackedModel
    Kp: Array
    Kd: Array
    Q: Array
    params: Array  # [‖K‖, ε, V̇ from the plant (1/0), ρ(0), V(0), V̇ filter τ_f (0: none), V̇(0)]
    rho_law: tuple[int, Array]
    kp_gain: tuple[int, Array, Array]
    kd_gain: tuple[int, Array, Array]
    signals: tuple[tuple[str, tuple[int, ...]], ...]  # logged names and per-sample shapes
    controller: Any = field(repr=False)

    @property
    def n_signals(self) -> int:
        return sum(int(np.prod(shape)) for _, shape in self.signals)

    def initial_params(self, q0: Array, dq0: Array, ref0: Any) -> Array:
        """params with ρ(0), V(0), V̇(0) from the controller's own ``init``."""
        params = self.params.copy()
        if self.kind == ROBUST:
            state = self.controller.init(q0, dq0, ref0)
            params[3], params[4], params[6] = state.rho, state.V, state.Vdot
        return params


def _pack_rho(law: Any) -> tuple[int, Array] | str:
    from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho

    if type(law) is FixedRho:
        return RHO_FIXED, np.array([law.rho], dtype=float)
    if type(law) is BoundRho:
        return RHO_BOUND, np.array([law.alpha, law.Q_M, law.Phi, law.B_M], dtype=float)
    if type(law) is AdaptiveRho:
        return RHO_ADAPTIVE, np.array(
            [law.rate, law.rho0, law.dead_zone, law.vdot_threshold, law.leakage, law.rho_max],
            dtype=float,
        )
    return f"no compiled form of the rho law {type(law).__name__}"


def _pack_gain(gain: Any, n: int) -> tuple[int, Array, Array] | str:
    from robustarm.control.gains import (
        ConstantGain,
        NonlinearDerivativeGain,
        NonlinearProportionalGain,
    )

    P = np.zeros((3, n))
    if type(gain) is ConstantGain:
        return GAIN_CONSTANT, np.ascontiguousarray(gain.K, dtype=float), P
    if type(gain) is NonlinearProportionalGain:
        P[0], P[1] = gain.k, gain.c
        return GAIN_PROPORTIONAL, np.ascontiguousarray(gain.off_diagonal, dtype=float), P
    if type(gain) is NonlinearDerivativeGain:
        P[0], P[1], P[2] = gain.h, gain.r, gain.s
        return GAIN_DERIVATIVE, np.zeros((n, n)), P
    return f"no compiled form of the gain {type(gain).__name__}"


def pack_controller(controller: Controller) -> PackedController | str:
    """The packed controller, or why it has none."""
    from robustarm.control.computed_torque import ComputedTorque
    from robustarm.control.pd_plus import PDPlus
    from robustarm.control.robust import RobustInverseDynamics

    model_of: Any = getattr(controller, "model", None)
    if type(controller) not in (ComputedTorque, RobustInverseDynamics, PDPlus):
        return f"no compiled form of the controller {type(controller).__name__}"
    model = pack_model(model_of)
    if isinstance(model, str):
        return f"the controller's model: {model}"
    n = model_of.n
    none_gain: tuple[int, Array, Array] = (GAIN_CONSTANT, np.zeros((n, n)), np.zeros((3, n)))
    none_rho: tuple[int, Array] = (RHO_FIXED, np.zeros(1))
    zeros = np.zeros((n, n))
    params = np.zeros(7)
    c: Any = controller
    if type(controller) is ComputedTorque:
        return PackedController(
            CT, model, _c(c.Kp), _c(c.Kd), np.zeros((2 * n, 2 * n)), params, none_rho,
            none_gain, none_gain, (("y", (n,)),), controller,
        )  # fmt: skip
    if type(controller) is RobustInverseDynamics:
        rho = _pack_rho(c.rho_law)
        if isinstance(rho, str):
            return rho
        params[:3] = c.K_norm, c.epsilon, float(c.vdot_source == "plant_acceleration")
        params[5] = c.filter_time
        signals = (("rho", ()), ("V", ()), ("Vdot", ()), ("z", (n,)), ("w", (n,)))
        return PackedController(
            ROBUST, model, _c(c.Kp), _c(c.Kd), _c(c.Q), params, rho, none_gain, none_gain,
            signals, controller,
        )  # fmt: skip
    kp, kd = _pack_gain(c.Kp, n), _pack_gain(c.Kd, n)
    for gain in (kp, kd):
        if isinstance(gain, str):
            return gain
    assert not isinstance(kp, str) and not isinstance(kd, str)
    return PackedController(
        PD_PLUS, model, zeros, zeros, np.zeros((2 * n, 2 * n)), params, none_rho, kp, kd,
        (("Kp", (n, n)), ("Kd", (n, n))), controller,
    )  # fmt: skip


def _c(a: Array) -> Array:
    return np.ascontiguousarray(a, dtype=float)


def _pack(plant: Plant, controller: Controller) -> tuple[PackedModel, PackedController] | str:
    if type(plant) is not Plant:
        return f"no compiled form of the plant {type(plant).__name__}"
    if plant.conditions:  # actuator limits, a disturbance, a payload change
        return f"{', '.join(plant.conditions)}: run in the reference loop"
    model = pack_model(plant.model)
    if isinstance(model, str):
        return f"the plant's model: {model}"
    packed = pack_controller(controller)
    if isinstance(packed, str):
        return packed
    if packed.model.fv.shape != model.fv.shape:
        return "the controller's model and the plant have different numbers of joints"
    return model, packed


def prepare(plant: Plant, controller: Controller) -> tuple[PackedModel, PackedController] | str:
    """The packed plant model and controller for the compiled loop, or why there are none."""
    if not numba_available():
        return "numba is not installed"
    return _pack(plant, controller)


def compiled_support(plant: Plant, controller: Controller) -> str | None:
    """None when ``simulate`` can run this plant and controller compiled, else the reason."""
    if not numba_available():
        return "numba is not installed"
    packed = _pack(plant, controller)
    return packed if isinstance(packed, str) else None


__all__ = ["ENGINES", "Engine", "compiled_support", "pack_controller", "pack_model", "prepare"]
