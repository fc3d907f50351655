"""A model's own NumPy arithmetic run on sympy symbols, and the result printed as C with cse.

The closed-form models keep B, C, g and Y in plain functions of a packed parameter vector
(:mod:`robustarm.models.closed_form`). Running *those functions* with sympy symbols in place of
numbers gives the expressions the Python model evaluates, so the generated C follows the
model's own code rather than a second derivation of it. The functions reach NumPy through the
module name ``np``; :func:`traced` runs a copy of a function whose ``np`` (and the assembling
helpers it calls) work on object arrays of sympy expressions.
"""

from __future__ import annotations

import types
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import sympy  # type: ignore[import-untyped]

from robustarm.models.closed_form import assemble


def _elementwise(f: Callable[[Any], Any]) -> Callable[[Any], Any]:
    ufunc = np.frompyfunc(f, 1, 1)
    return lambda x: ufunc(x)


class _SymbolicNumpy(types.SimpleNamespace):
    """``np`` as the traced functions see it: NumPy, with the functions sympy must evaluate."""

    def __getattr__(self, name: str) -> Any:
        return getattr(np, name)


def _empty(shape: Any, dtype: Any = None) -> Any:
    return np.empty(shape, dtype=object)


SYMBOLIC_NUMPY = _SymbolicNumpy(
    cos=_elementwise(sympy.cos),
    sin=_elementwise(sympy.sin),
    sqrt=_elementwise(sympy.sqrt),
    exp=_elementwise(sympy.exp),
    abs=_elementwise(sympy.Abs),
    empty=_empty,
    pi=sympy.pi,
)


def traced(f: Callable[..., Any]) -> Callable[..., Any]:
    """A copy of ``f`` whose ``np`` and assembling helpers accept sympy expressions."""
    names = dict(f.__globals__)
    names["np"] = SYMBOLIC_NUMPY
    names["_unpack"] = tuple
    for helper in ("vector", "square"):
        copy = types.FunctionType(
            getattr(assemble, helper).__code__, {**vars(assemble), "np": SYMBOLIC_NUMPY}
        )
        names[f"_{helper}"] = copy
    return types.FunctionType(f.__code__, names, f.__name__, f.__defaults__, f.__closure__)


def symbols(prefix: str, count: int) -> list[sympy.Symbol]:
    """``prefix_0`` … ``prefix_{count-1}``: one symbol per entry of a C array ``prefix``."""
    return [sympy.Symbol(f"{prefix}_{i}", real=True) for i in range(count)]


def _number(x: Any) -> Any:
    """A float entry as a sympy Float that prints with every digit (Python's repr)."""
    return sympy.Float(repr(float(x)), 17) if isinstance(x, (float, np.floating)) else x


def c_assignments(
    outputs: Sequence[tuple[str, Any]], inputs: Sequence[tuple[str, int]], *, indent: str = "    "
) -> list[str]:
    """C statements computing each ``(target, expression)`` with common subexpressions shared.

    inputs : the C arrays the expressions read, as (name, size): their symbols are
    ``name_i`` (see :func:`symbols`), bound to ``name[i]`` at the top.
    """
    exprs = [sympy.sympify(_number(e)) for _, e in outputs]
    replacements, reduced = sympy.cse(
        exprs, symbols=sympy.numbered_symbols("x"), optimizations=None
    )
    used = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
    lines = []
    for name, size in inputs:
        for i in range(size):
            if sympy.Symbol(f"{name}_{i}", real=True) in used:
                lines.append(f"{indent}const double {name}_{i} = {name}[{i}];")
    for symbol, expr in replacements:
        lines.append(f"{indent}const double {symbol} = {sympy.ccode(expr, standard='c99')};")
    for (target, _), expr in zip(outputs, reduced, strict=True):
        lines.append(f"{indent}{target} = {sympy.ccode(expr, standard='c99')};")
    return lines
