"""A law's C taped from its Python: the law's own ``init`` and ``__call__`` run once on recorded
values (:mod:`robustarm.codegen.tape`), and what they computed is printed as the C of
``*_init`` and ``*_step``. The law is then written once, in ``control/``; the reference loop
runs that text and the compiled loop and ``export`` run the C printed from it, operation for
operation in the law's own order (NumPy's ``@`` on recorded values sums left to right, as the
C helpers do).

What the law's Python sees during the tape:

* ``q``, ``dq``, the reference and ``t`` as recorded values (the step's C arguments);
* its float fields (gains, widths, rates) as recorded values too, read from ``static double``
  constants, so a tuning trial that changes only them sets them at run time (one build per
  law shape); other fields (ints, strings, flags) as they are, baked into the text;
* its model as calls of the generated model functions (:meth:`_ModelCalls.mass_matrix` is
  ``model_mass(q, B)``, …);
* its state as the fields of the C state struct.

A law is taped when its body is straight arithmetic on those values: ``+ − × /``, ``@``,
``np.sqrt``/``np.abs``/``np.tanh``-style functions, and for choices :func:`robustarm.kernels.
sign`, ``clip``, ``isfinite`` and ``where`` (a Python ``if`` on a recorded value cannot be
taped, nor a cast to float). A law that is not taped keeps a hand-written emitter in
``codegen/laws/`` (the robust law's ρ laws, Slotine–Li's regressor, PD+'s gain objects; the
reasons in docs/engine.md), or runs in the reference loop only.
"""

from __future__ import annotations

import dataclasses
import re
import sys
from typing import Any

import numpy as np

from robustarm.codegen.laws.common import LawCode, Signal, constant, describe
from robustarm.codegen.tape import Tape, Var, straight_line
from robustarm.resources import ConfigError
from robustarm.trajectories import Reference

# C names the law's constants may not take: the file's macros, math.h's, the model's prefix
_RESERVED = {"N", "P", "STATUS_OK", "STATUS_SATURATED", "NAN", "INFINITY", "HUGE_VAL", "M_PI",
             "EOF", "NULL"}  # fmt: skip
_STEP_INPUTS = ("t", "q", "dq", "q_d", "dq_d", "ddq_d")


class _ModelCalls:
    """The controller's model during a tape: each method a call of its generated C function."""

    def __init__(self, tape: Tape, n: int) -> None:
        self.tape, self.n = tape, n

    def mass_matrix(self, q: Any) -> Any:
        return np.array(self.tape.call("model_mass", [q], self.n * self.n),
                        dtype=object).reshape(self.n, self.n)  # fmt: skip

    def coriolis(self, q: Any, dq: Any) -> Any:
        return np.array(self.tape.call("model_coriolis", [q, dq], self.n * self.n),
                        dtype=object).reshape(self.n, self.n)  # fmt: skip

    def gravity(self, q: Any) -> Any:
        return np.array(self.tape.call("model_gravity", [q], self.n), dtype=object)

    def friction(self, dq: Any) -> Any:
        return np.array(self.tape.call("model_friction", [dq], self.n), dtype=object)

    def inverse_dynamics(self, q: Any, dq: Any, ddq: Any) -> Any:
        return np.array(self.tape.call("model_inverse_dynamics", [q, dq, ddq], self.n),
                        dtype=object)  # fmt: skip


def _recorded(tape: Tape, name: str, value: Any) -> Any:
    """``value``'s shape as values read from the C name (``NAME`` or ``NAME[k]``)."""
    array = np.asarray(value)
    if array.ndim == 0:
        return Var(tape, name, -1)
    return np.array(tape.inputs(name, array.size), dtype=object).reshape(array.shape)


def _is_number(value: Any) -> bool:
    if isinstance(value, bool | int | str) or value is None:
        return False
    if isinstance(value, float):
        return True
    return isinstance(value, np.ndarray) and value.dtype.kind == "f"


def _constant_name(field: str) -> str:
    name = field.upper()
    if (not re.fullmatch(r"[A-Z][A-Z0-9_]*", name) or name in _RESERVED
            or name.startswith(("P_", "MODEL_", "LOOP_", "ROBUSTARM_"))):  # fmt: skip
        name = f"LAW_{re.sub(r'[^A-Z0-9_]', '_', name)}"
    return name


def _on_tape(controller: Any, tape: Tape, n: int) -> tuple[Any, list[tuple[str, str, Any]]]:
    """A copy of ``controller`` whose float fields and model are recorded, and its constants
    (field, C name, value)."""
    ghost = object.__new__(type(controller))
    constants = []
    for f in dataclasses.fields(controller):
        value = getattr(controller, f.name)
        if f.name == "model":
            value = _ModelCalls(tape, n)
        elif f.init and _is_number(value):
            name = _constant_name(f.name)
            constants.append((f.name, name, value))
            value = _recorded(tape, name, value)
        object.__setattr__(ghost, f.name, value)  # no __post_init__: it would check numbers
    names = [c for _, c, _ in constants]
    twice = sorted({c for c in names if names.count(c) > 1})
    if twice:
        raise ConfigError(f"controller: {type(controller).__name__}'s fields "
                          f"{[f for f, c, _ in constants if c == twice[0]]} would share the C "
                          f"name {twice[0]}: rename one")  # fmt: skip
    return ghost, constants


def _state_fields(state: Any) -> list[tuple[str, int, bool, bool]]:
    """(name, size, is an array, logged) of each field of a law's state."""
    out = []
    for f in dataclasses.fields(state):
        value = np.asarray(getattr(state, f.name), dtype=object)
        out.append((f.name, value.size, value.ndim > 0, f.metadata.get("log", True)))
    return out


def _c_name(name: str, k: int, array: bool) -> str:
    return f"s->{name}[{k}]" if array else f"s->{name}"


def _assignments(state: Any, fields: list[tuple[str, int, bool, bool]]) -> list[tuple[str, Any]]:
    out = []
    for name, _, array, _ in fields:
        values = np.ravel(np.asarray(getattr(state, name), dtype=object))
        out += [(_c_name(name, k, array), v) for k, v in enumerate(values)]
    return out


def _reads(tape: Tape, outputs: list[tuple[str, Any]]) -> set[str]:
    """The C arrays and scalars (inputs) the outputs depend on."""
    seen: set[int] = set()
    names: set[str] = set()
    stack = [x for _, x in outputs if isinstance(x, Var)]
    while stack:
        v = stack.pop()
        if v.index < 0:
            names.add(v.name.partition("[")[0])
            continue
        if v.index in seen:
            continue
        seen.add(v.index)
        stack += list(tape.lines[v.index][2])
    return names


def _body(tape: Tape, outputs: list[tuple[str, Any]], parameters: tuple[str, ...]) -> list[str]:
    reads = _reads(tape, outputs)
    unused = [f"    (void){p};" for p in parameters if p not in reads]
    return [*unused, *straight_line(tape, outputs)]


def _title(controller: Any) -> tuple[str, str]:
    module = sys.modules[type(controller).__module__]
    first = (module.__doc__ or type(controller).__name__).strip().splitlines()[0]
    title = first.split(":")[0].split(" (")[0].rstrip(".")
    return title, f"taped from {type(controller).__module__}.{type(controller).__name__}"


def traced_key(controller: Any) -> Any:
    """What decides whether ``controller`` tapes, and into which text: its class, its joints
    and the fields that are baked in as they are (not its float fields, which the tape records);
    None where a field is not hashable."""
    if not dataclasses.is_dataclass(controller):
        return None
    model = getattr(controller, "model", None)
    baked = []
    for f in dataclasses.fields(controller):
        value = getattr(controller, f.name)
        if f.name == "model":
            continue
        if _is_number(value):  # recorded, but its shape is the text's
            baked.append((f.name, ("shape", np.shape(value))))
            continue
        try:
            hash(value)
        except TypeError:
            return None
        baked.append((f.name, value))
    return (type(controller), getattr(model, "n", None), tuple(baked))


def traced_code(controller: Any) -> LawCode:
    """``controller``'s law as C, taped from its ``init`` and ``__call__``; ConfigError (one
    line, naming what stopped the tape) for a law whose Python cannot be taped."""
    name = type(controller).__name__
    model = getattr(controller, "model", None)
    if model is None or not dataclasses.is_dataclass(controller):
        raise ConfigError(f"controller: a {name} cannot be exported (not a law on a model)")
    if getattr(controller, "needs_plant_acceleration", False):
        raise ConfigError(f"controller: {name} reads the plant's true acceleration, a "
                          "privileged simulation signal no robot has")  # fmt: skip
    n = model.n
    try:
        start = Tape()
        ghost, constants = _on_tape(controller, start, n)
        q0, dq0 = (np.array(start.inputs(a, n), dtype=object) for a in ("q0", "dq0"))
        ref0 = Reference(*(np.array(start.inputs(a, n), dtype=object)
                           for a in ("q_d", "dq_d", "ddq_d")))  # fmt: skip
        state0 = ghost.init(q0, dq0, ref0)
        fields = _state_fields(state0)
        init_out = _assignments(state0, fields)
        if _reads(start, init_out) & {"q_d", "dq_d", "ddq_d"}:
            raise ConfigError(f"controller: {name}.init reads the reference, which the C init "
                              "(q0, q̇0 only) does not have")  # fmt: skip

        tape = Tape()
        ghost, constants = _on_tape(controller, tape, n)
        t = Var(tape, "t", -1)
        q, dq, q_d, dq_d, ddq_d = (np.array(tape.inputs(a, n), dtype=object)
                                   for a in _STEP_INPUTS[1:])  # fmt: skip
        state_in = object.__new__(type(state0))
        for field, size, array, _ in fields:
            value: Any = (np.array(tape.inputs(f"s->{field}", size), dtype=object)
                          if array else Var(tape, f"s->{field}", -1))  # fmt: skip
            if array:
                value = value.reshape(np.shape(getattr(state0, field)))
            object.__setattr__(state_in, field, value)
        tau, state = ghost(t, q, dq, Reference(q_d, dq_d, ddq_d), state_in)
        for field, size, array, _ in fields:
            after = np.asarray(getattr(state, field), dtype=object)
            if after.size != size or (after.ndim > 0) != array:
                before = np.shape(getattr(state0, field))
                raise ConfigError(f"controller: {name}'s state field {field!r} has shape "
                                  f"{before} after init and {after.shape} after a step: a "
                                  "state keeps its shape")  # fmt: skip
        tau = np.ravel(np.asarray(tau, dtype=object))
        if tau.shape != (n,):
            raise ConfigError(f"controller: {name} returned {tau.shape[0]} torques for {n} joints")
        step_out = [(f"tau[{i}]", x) for i, x in enumerate(tau)] + _assignments(state, fields)
        init = _body(start, init_out, ("q0", "dq0"))
        step = _body(tape, step_out, _STEP_INPUTS)
    except (TypeError, AttributeError, ValueError, IndexError) as stopped:
        raise ConfigError(f"controller: {name}'s law cannot be taped into C ({stopped})") from None
    title, equations = _title(controller)
    return LawCode(
        title=title,
        equations=equations,
        constants=tuple(constant(c, v) for _, c, v in constants),
        state=tuple(
            f"double {f}[{size}];" if array else f"double {f};" for f, size, array, _ in fields
        ),
        signals=tuple(Signal(f, size, f) for f, size, _, logged in fields if logged),
        init=tuple(init),
        step=tuple(step),
        parameters=tuple((f, describe(v)) for f, _, v in constants),
    )


__all__ = ["traced_code"]
