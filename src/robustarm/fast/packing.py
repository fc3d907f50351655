"""Packing: the plant and controller objects as the compiled loop sees them, or why it cannot.

A plant and a controller are *supported* when every part has a packed form the compiled loop
knows (:mod:`robustarm.fast.compiled`): closed-form models (:class:`~robustarm.models.TwoLinkArm`,
:class:`~robustarm.models.closed_form.scara.ScaraArm`) and Pinocchio trees of revolute and prismatic
joints (:class:`~robustarm.models.tree.model.PinocchioModel`,
:mod:`robustarm.models.tree.recursions.rigid_body`)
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
from robustarm.fast.packed import (
    ADAPTIVE_RHO,
    BOUND_RHO,
    CONSTANT_GAIN,
    DERIVATIVE_GAIN,
    FIXED_RHO,
    PROPORTIONAL_GAIN,
    GainPacked,
    RhoPacked,
    ScaraPacked,
    TreePacked,
    TwoLinkPacked,
)
from robustarm.models.base import Model
from robustarm.plant import Plant
from robustarm.types import Array

Engine = Literal["auto", "compiled", "reference"]
ENGINES: tuple[Engine, ...] = ("auto", "compiled", "reference")

# The laws the compiled loop knows (robustarm.fast.loops builds one loop per law and family).
CT, ROBUST, PD_PLUS = 0, 1, 2
LAWS = ("computed_torque", "robust", "pd_plus")


@functools.cache
def numba_available() -> bool:
    """Whether numba can be imported (the compiled engine needs it)."""
    import importlib.util

    return importlib.util.find_spec("numba") is not None


# -- packing -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class PackedModel:
    """A model as the compiled loop sees it: its family (a class of robustarm.fast.packed),
    packed parameters theta (P,), friction."""

    family: type
    theta: Array
    fv: Array
    fs: Array

    def spec(self, theta: Array | None = None) -> Any:
        """The family's packed tuple (with other parameters ``theta``)."""
        return self.family(self.theta if theta is None else theta, self.fv, self.fs)

    @property
    def is_tree(self) -> bool:
        return self.family is TreePacked


def _friction_arrays(model: Any, n: int) -> tuple[Array, Array]:
    friction = model.joint_friction
    fv = np.array(friction.viscous, dtype=float) if friction.viscous else np.zeros(n)
    fs = np.array(friction.coulomb, dtype=float) if friction.coulomb else np.zeros(n)
    return fv, fs


def pack_model(model: Model) -> PackedModel | str:
    """The packed model, or why it has none."""
    from robustarm.models.closed_form.scara import ScaraArm
    from robustarm.models.closed_form.two_link import TwoLinkArm

    family: type
    if type(model) is TwoLinkArm:
        family, theta = TwoLinkPacked, model.theta
    elif type(model) is ScaraArm:
        family, theta = ScaraPacked, model.theta
    elif type(model).__name__ == "PinocchioModel":
        from robustarm.models.tree.model import PinocchioModel
        from robustarm.models.tree.recursions.tree_pack import pack_tree

        if type(model) is not PinocchioModel:
            return f"no compiled form of the model {type(model).__name__}"
        packed = pack_tree(model.tree)
        if isinstance(packed, str):
            return f"the Pinocchio tree: {packed}"
        family, theta = TreePacked, packed
    else:
        return f"no compiled form of the model {type(model).__name__}"
    fv, fs = _friction_arrays(model, model.n)
    return PackedModel(family, np.ascontiguousarray(theta, dtype=float), fv, fs)


@dataclass(frozen=True)
class PackedController:
    """A controller as the compiled loop sees it (see robustarm.fast.loops); ``signals``: the
    logged fields of the controller's state class (names and per-sample shapes)."""

    kind: int  # CT, ROBUST or PD_PLUS
    model: PackedModel
    Kp: Array
    Kd: Array
    Q: Array
    params: Array  # [‖K‖, ε, V̇ from the plant (1/0), ρ(0), V(0), V̇ filter τ_f (0: none), V̇(0)]
    rho_law: Any  # a ρ law of robustarm.fast.packed
    kp_gain: Any  # a gain of robustarm.fast.packed
    kd_gain: Any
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


def _pack_rho(law: Any) -> Any:
    from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho

    if type(law) is FixedRho:
        return RhoPacked(FIXED_RHO, np.array([law.rho], dtype=float))
    if type(law) is BoundRho:
        p = np.array([law.alpha, law.Q_M, law.Phi, law.B_M], dtype=float)
        return RhoPacked(BOUND_RHO, p)
    if type(law) is AdaptiveRho:
        return RhoPacked(
            ADAPTIVE_RHO,
            np.array(
                [law.rate, law.rho0, law.dead_zone, law.vdot_threshold, law.leakage, law.rho_max],
                dtype=float,
            ),
        )
    return f"no compiled form of the rho law {type(law).__name__}"


def _pack_gain(gain: Any, n: int) -> Any:
    from robustarm.control.gains import (
        ConstantGain,
        NonlinearDerivativeGain,
        NonlinearProportionalGain,
    )

    P = np.zeros((3, n))
    if type(gain) is ConstantGain:
        return GainPacked(CONSTANT_GAIN, np.ascontiguousarray(gain.K, dtype=float), P)
    if type(gain) is NonlinearProportionalGain:
        P[0], P[1] = gain.k, gain.c
        M = np.ascontiguousarray(gain.off_diagonal, dtype=float)
        return GainPacked(PROPORTIONAL_GAIN, M, P)
    if type(gain) is NonlinearDerivativeGain:
        P[0], P[1], P[2] = gain.h, gain.r, gain.s
        return GainPacked(DERIVATIVE_GAIN, np.zeros((n, n)), P)
    return f"no compiled form of the gain {type(gain).__name__}"


def logged_layout(controller: Controller, n: int) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """The names and per-sample shapes of what the reference loop logs for ``controller``:
    the fields of its state class (:func:`~robustarm.control.base.logged_signals`), read from
    the state it starts from at rest."""
    from robustarm.control.base import logged_signals
    from robustarm.trajectories import Reference

    zeros = np.zeros(n)
    state = controller.init(zeros, zeros, Reference(zeros, zeros, zeros))
    return tuple((name, np.shape(value)) for name, value in logged_signals(state).items())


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
    # What a law does not read: typed like the real ones, so each loop compiles one way.
    none_gain = GainPacked(CONSTANT_GAIN, np.zeros((n, n)), np.zeros((3, n)))
    none_rho = RhoPacked(FIXED_RHO, np.zeros(1))
    zeros = np.zeros((n, n))
    params = np.zeros(7)
    signals = logged_layout(controller, n)
    c: Any = controller
    if type(controller) is ComputedTorque:
        return PackedController(
            CT, model, _c(c.Kp), _c(c.Kd), np.zeros((2 * n, 2 * n)), params, none_rho,
            none_gain, none_gain, signals, controller,
        )  # fmt: skip
    if type(controller) is RobustInverseDynamics:
        rho = _pack_rho(c.rho_law)
        if isinstance(rho, str):
            return rho
        params[:3] = c.K_norm, c.epsilon, float(c.vdot_source == "plant_acceleration")
        params[5] = c.filter_time
        return PackedController(
            ROBUST, model, _c(c.Kp), _c(c.Kd), _c(c.Q), params, rho, none_gain, none_gain,
            signals, controller,
        )  # fmt: skip
    kp, kd = _pack_gain(c.Kp, n), _pack_gain(c.Kd, n)
    for gain in (kp, kd):
        if isinstance(gain, str):
            return gain
    return PackedController(
        PD_PLUS, model, zeros, zeros, np.zeros((2 * n, 2 * n)), params, none_rho, kp, kd,
        signals, controller,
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


__all__ = [
    "CT",
    "ENGINES",
    "LAWS",
    "PD_PLUS",
    "ROBUST",
    "Engine",
    "compiled_support",
    "logged_layout",
    "pack_controller",
    "pack_model",
    "prepare",
]
