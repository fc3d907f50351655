"""The controller interface and the inverse-dynamics arithmetic the laws share.

A controller has immutable gains and an explicit state::

    state = controller.init(q0, dq0, ref0)
    tau, state = controller(t, q, dq, ref, state, plant_acceleration=...)

Everything worth plotting (ρ, V, V̇, z, ...) is a field of the state, so the simulator logs it
without knowing the controller. ``plant_acceleration`` is a privileged signal: the true plant's
q̈ at the current sample as a function of the torque applied, ``tau -> ddq``. Only controllers
with ``needs_plant_acceleration = True`` receive it; no real controller could.

Each law's arithmetic is a :func:`~robustarm.kernels.kernel` (a plain function of arrays that
writes its outputs into arrays) which the law's object calls and the compiled loop compiles, so
there is one implementation of every law. Where a kernel needs the model or the plant it calls a
:func:`~robustarm.kernels.boundary` below: here they call the objects, and the compiled engine
substitutes versions over packed parameters.

Checklists (docs/design.md has the same, with the reasons)
---------------------------------------------------------------
**A controller** is three files: the law, its registration, its test.

1. The law, ``control/<name>.py``: a frozen dataclass holding the controller's model and its
   gains, validated in ``__post_init__`` (:func:`as_gain_matrix` for K_P-like gains);
   ``needs_plant_acceleration``; ``init(q0, dq0, ref0) -> state`` and
   ``__call__(t, q, dq, ref, state, *, plant_acceleration=None) -> (tau, state)``, tau (n,).
   Its state is a frozen dataclass and holds all its memory (an integral, a filter, ρ): the law
   object never changes, so a run replays from any logged state. Every state field is logged
   by name; mark scratch ``field(metadata={"log": False})``. The seed's symbols and equation
   numbers in the docstrings.
2. Its registration, one :class:`~robustarm.config.controllers.ControllerEntry` in
   ``config/controllers.py``: the ``[controller]`` table as a frozen dataclass (``type:
   Literal["<name>"]``, the keys with their units and defaults), ``build(table, model)`` and an
   ``example`` table for the seed's two-link arm. The schema, the reader's messages,
   ``build_controller`` and the conformance suite all read the registry; nothing else lists
   controllers.
3. Its test, ``tests/control/test_<name>.py``: the law's arithmetic against its equation on a
   hand-made state. ``tests/control/test_conformance.py`` runs every registered controller
   without being told (shapes, finiteness, determinism, frozen state, replay from a logged
   state, the table's round trip through a file).

A law written as straight arithmetic (``@``, NumPy functions, and
:func:`robustarm.kernels.sign`, ``clip``, ``isfinite``, ``where`` for choices) runs compiled and
exports with nothing more: its C is taped from its Python (``codegen/laws/traced.py``). One that
branches on a measured value runs in the reference engine (``engine="auto"`` falls back by
itself) unless it has a hand-written emitter in ``codegen/laws/`` (``EMITTERS``).

**A model family**: ``models/<family>/`` with an ``__init__.py`` that names its public API; a
class that follows :class:`~robustarm.models.base.Model` (C in the Christoffel form, parameters a
frozen dataclass in SI units); one :class:`~robustarm.models.registry.ModelFamily` in
``models/registry.py`` whose examples exercise what the family can do (motors, payloads,
prismatic joints), which ``tests/models/test_conformance.py`` checks (B symmetric positive
definite, Ḃ − 2C skew, energy kept with τ = 0, forward ∘ inverse = identity); and a cross-check
against an independent family in ``tests/models/test_<family>.py``.

**A robot**: a loader and a :class:`~robustarm.models.robots.RobotInfo` in ``models/robots.py``
(``robustarm robots``, ``plant.robot = "<name>"`` and the conformance suite pick it up), and,
to bundle an experiment on it, a file in ``experiments/`` (tests/golden then needs its record
extended, in a commit of its own).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from robustarm.kernels import (
    add_into,
    boundary,
    isfinite,
    kernel,
    matvec_add_into,
    matvec_into,
    sub_into,
    where,
)
from robustarm.models.base import Model, bias_forces
from robustarm.trajectories import Reference
from robustarm.types import Array

PlantAcceleration = Callable[[Array], Array]


class Controller(Protocol):
    @property
    def needs_plant_acceleration(self) -> bool:
        """Whether the controller reads the privileged ``plant_acceleration`` signal."""
        ...

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> Any: ...

    def __call__(
        self,
        t: float,
        q: Array,
        dq: Array,
        ref: Reference,
        state: Any,
        *,
        plant_acceleration: PlantAcceleration | None = None,
    ) -> tuple[Array, Any]: ...


def logged_signals(state: Any) -> dict[str, Any]:
    """The fields of a controller state that the simulator records (all but ``log=False``)."""
    return {
        f.name: getattr(state, f.name)
        for f in dataclasses.fields(state)
        if f.metadata.get("log", True)
    }


def as_gain_matrix(name: str, gain: Array, n: int | None = None) -> Array:
    """A gain given as a diagonal (n,) or a full (n, n) matrix, as a symmetric PD (n, n) matrix."""
    K = np.asarray(gain, dtype=float)
    if K.ndim == 1:
        K = np.diag(K)
    if K.ndim != 2 or K.shape[0] != K.shape[1] or (n is not None and K.shape[0] != n):
        expected = f"{n} values or an {n}x{n} matrix" if n else "a list or a square matrix"
        raise ValueError(f"{name} has shape {np.shape(gain)}: expected {expected}")
    if not np.all(np.isfinite(K)) or not np.allclose(K, K.T):
        raise ValueError(f"{name} = {K.tolist()}: expected a finite symmetric matrix")
    if np.linalg.eigvalsh(K).min() <= 0:
        raise ValueError(f"{name} = {K.tolist()}: expected a positive definite gain")
    return K


def positive_vector(name: str, values: Array, n: int) -> Array:
    """``values`` as (n,) finite positive numbers (a law's widths, rates, bandwidths), or a
    ValueError naming ``name`` and what was expected."""
    array = np.asarray(values, dtype=float)
    if array.shape != (n,) or not np.all(np.isfinite(array)) or not np.all(array > 0):
        raise ValueError(f"{name} = {np.asarray(values).tolist()}: expected {n} positive numbers")
    return array


def elapsed(t: Any, t_prev: Any) -> Any:
    """t − t_prev, or 0 at the first sample (t_prev NaN): the period a law's sum or observer
    advances by, written with the choices the C tape prints (kernels.where)."""
    return where(isfinite(t_prev), t - t_prev, 0.0)


def sliding_terms(Lambda: Array, q: Array, dq: Array, ref: Reference) -> tuple[Array, Array, Array]:
    """s = q̃̇ + Λ q̃, q̇_r = q̇_d + Λ q̃ and q̈_r = q̈_d + Λ q̃̇ of the sliding-mode laws (Slotine &
    Li 1991, §7.2 and §9.3), Λ (n,)."""
    e, de = ref.q - q, ref.dq - dq
    return de + Lambda * e, ref.dq + Lambda * e, ref.ddq + Lambda * de


@kernel
def tracking_error_into(q: Array, dq: Array, q_d: Array, dq_d: Array, e: Array, de: Array) -> None:
    """e = q̃ = q_d − q and de = q̃̇ = q̇_d − q̇ (§3.1, eq. 3.9), each (n,)."""
    sub_into(q_d, q, e)
    sub_into(dq_d, dq, de)


@kernel
def outer_loop_into(Kp: Array, Kd: Array, ddq_d: Array, e: Array, de: Array, y: Array) -> None:
    """y = q̈_d + K_D q̃̇ + K_P q̃ (eq. 3.8, 3.20 without w) : (n,)."""
    matvec_into(Kd, de, y)
    add_into(ddq_d, y, y)
    matvec_add_into(Kp, e, y)


def tracking_error(q: Array, dq: Array, ref: Reference) -> tuple[Array, Array]:
    """q̃ = q_d − q and its rate (§3.1, eq. 3.9)."""
    shape = np.broadcast_shapes(np.shape(q), np.shape(ref.q))
    e, de = np.empty(shape), np.empty(shape)
    tracking_error_into(q, dq, ref.q, ref.dq, e, de)
    return e, de


def outer_loop(Kp: Array, Kd: Array, ref: Reference, e: Array, de: Array) -> Array:
    """y = q̈_d + K_D q̃̇ + K_P q̃ (eq. 3.8, 3.20 without w) : (n,)."""
    y = np.empty(np.broadcast_shapes(np.shape(e), np.shape(ref.ddq)))
    outer_loop_into(Kp, Kd, ref.ddq, e, de, y)
    return y


def inverse_dynamics_torque(model: Model, q: Array, dq: Array, y: Array) -> Array:
    """u = B̂(q) y + n̂(q, q̇) on the controller's own model (eq. 3.5, 3.11) : (n,).

    A model with an ``inverse_dynamics(q, dq, ddq)`` method of its own (a Pinocchio tree: one
    recursive Newton–Euler pass) computes the same quantity by it.
    """
    own = getattr(model, "inverse_dynamics", None)
    if own is not None:
        return np.asarray(own(q, dq, y), dtype=float)
    return model.mass_matrix(q) @ y + bias_forces(model, q, dq)


# -- boundaries: where a law's kernel reaches its model or the plant -------------------------


@boundary
def inverse_dynamics_into(
    model: Model, q: Array, dq: Array, y: Array, out: Array, work: Any
) -> None:
    """out = B̂(q) y + n̂(q, q̇) of the controller's model (``work``: compiled-loop scratch)."""
    out[:] = inverse_dynamics_torque(model, q, dq, y)


@boundary
def mass_and_bias_into(model: Model, q: Array, dq: Array, B: Array, nb: Array, work: Any) -> None:
    """B̂(q) (n, n) and n̂(q, q̇) = Ĉ q̇ + F̂(q̇) + ĝ (n,) of the controller's model (eq. 3.4)."""
    own = getattr(model, "mass_matrix_and_bias", None)
    if own is not None:
        B[:], nb[:] = own(q, dq)
    else:
        B[:] = model.mass_matrix(q)
        nb[:] = bias_forces(model, q, dq)


@kernel
def torque_into(B: Array, nb: Array, y: Array, tau: Array) -> None:
    """τ = B y + n (eq. 3.5) with B, n evaluated once per tick."""
    matvec_into(B, y, tau)
    add_into(tau, nb, tau)


@boundary
def model_terms_into(
    model: Model, q: Array, dq: Array, B: Array, C: Array, g: Array, work: Any
) -> None:
    """B(q), C(q, q̇) and g(q) of the controller's model into B, C (n, n) and g (n,)."""
    B[:] = model.mass_matrix(q)
    C[:] = model.coriolis(q, dq)
    g[:] = model.gravity(q)


@boundary
def plant_acceleration_into(
    plant: PlantAcceleration, q: Array, dq: Array, tau: Array, out: Array, work: Any
) -> None:
    """out = the true plant's q̈ at (q, q̇) under τ: the privileged signal (here the oracle)."""
    out[:] = plant(tau)
