"""Symbolic results compiled to numeric functions (sympy.lambdify with numpy) that broadcast
over batch axes like the closed-form models, and a :class:`~robustarm.models.base.Model` made
of them.

Every compiled function takes the state arrays it needs, each ``(..., n)``, and the parameter
values ``theta : (..., P)`` in ``chain.parameters`` order (see
:func:`robustarm.models.lagrange.symbolic.robots.parameter_values`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.friction import Friction
from robustarm.models.lagrange.symbolic.chain import SymbolicChain
from robustarm.models.lagrange.symbolic.lagrange import Dynamics, SymbolicRegressor
from robustarm.types import Array

Input = Literal["q", "dq", "ddq"]
Compiled = Callable[..., Array]


def compile_matrix(chain: SymbolicChain, M: sp.Matrix, inputs: tuple[Input, ...]) -> Compiled:
    """f(*states, theta) -> (..., rows, cols) for a matrix M in the chain's variables.

    ``inputs`` names the state arrays f takes before ``theta`` (e.g. ("q", "dq")).
    """
    v = chain.variables
    M = sp.Matrix(M).applyfunc(v.to_functions)
    rows, cols = M.shape
    args = [list(getattr(v, name)) for name in inputs] + [list(chain.parameters)]
    kernel = sp.lambdify(args, list(M), modules="numpy", cse=True)

    def evaluate(*arrays: Array) -> Array:
        arrays = tuple(np.asarray(a, dtype=float) for a in arrays)
        batch = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
        # lambdify unpacks each list argument along the first axis: move the joint axis there.
        entries = kernel(*(np.moveaxis(a, -1, 0) for a in arrays))
        entries = np.broadcast_arrays(np.zeros(batch), *entries)[1:]
        return np.stack(entries, axis=-1).reshape(*batch, rows, cols)

    return evaluate


@dataclass(frozen=True)
class CompiledChain:
    """The symbolic model compiled for one set of parameter values ``theta : (P,)``.

    A :class:`~robustarm.models.base.Model`, plus the derived regressor (eq. 2.71) and
    parameter vector (eq. 2.70).
    """

    chain: SymbolicChain
    dynamics: Dynamics
    symbolic_regressor: SymbolicRegressor
    theta: Array
    joint_friction: Friction = field(default_factory=Friction)
    _kernels: dict[str, Compiled] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.joint_friction.check_size(self.chain.n)
        d, r, ch = self.dynamics, self.symbolic_regressor, self.chain
        kernels = {
            "B": compile_matrix(ch, d.B, ("q",)),
            "C": compile_matrix(ch, d.C, ("q", "dq")),
            "g": compile_matrix(ch, d.g, ("q",)),
            "U": compile_matrix(ch, sp.Matrix([[d.U]]), ("q",)),
            "Y": compile_matrix(ch, r.Y, ("q", "dq", "ddq")),
            "pi": compile_matrix(ch, r.pi, ()),
        }
        object.__setattr__(self, "_kernels", kernels)

    @property
    def n(self) -> int:
        return self.chain.n

    def mass_matrix(self, q: Array) -> Array:
        return self._kernels["B"](q, self.theta)

    def coriolis(self, q: Array, dq: Array) -> Array:
        return self._kernels["C"](q, dq, self.theta)

    def gravity(self, q: Array) -> Array:
        return self._kernels["g"](q, self.theta)[..., 0]

    def potential_energy(self, q: Array) -> Array:
        return self._kernels["U"](q, self.theta)[..., 0, 0]

    def friction(self, dq: Array) -> Array:
        return self.joint_friction(dq)

    def regressor(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Y : (..., n, p) of the derived regressor."""
        return self._kernels["Y"](q, dq, ddq, self.theta)

    def parameter_vector(self) -> Array:
        """π : (p,) of the derived parameter vector."""
        return self._kernels["pi"](self.theta)[..., 0]
