"""Straight-line C from the compiled engine's own kernels, by running them on recorded values.

The rigid-body recursions (:mod:`robustarm.models.tree.recursions.rigid_body`) are scalar kernels
over a packed
tree. Run with the tree's numbers as they are and the joint variables as :class:`Var` s, every
operation that touches a joint variable is recorded as one C statement, in the kernel's own
order (so the C adds what the kernel adds, in the same order), while what depends on the tree
alone is computed in Python once and baked in as a literal. The loops over bodies unroll: the
result is the tree's RNEA/CRBA as straight-line code, with exact folds only (x·1, x + 0, x·0;
the last drops NaN propagation from a non-finite joint variable, which ``*_step`` reports by
its status anyway).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from robustarm.codegen.model_c import c_number


class Tape:
    """The statements recorded so far: ``lines[k] = (name, text, operands)``.

    A statement recorded twice (the same operation on the same values: a kernel run again on
    the same inputs) is recorded once, so several runs on one tape share what they have in
    common.
    """

    def __init__(self) -> None:
        self.lines: list[tuple[str, str, tuple[Var, ...]]] = []
        self._seen: dict[str, Var] = {}

    def record(self, text: str, operands: tuple[Var, ...]) -> Var:
        known = self._seen.get(text)
        if known is not None:
            return known
        var = Var(self, f"t{len(self.lines)}", len(self.lines))
        self.lines.append((var.name, text, operands))
        self._seen[text] = var
        return var

    def inputs(self, array: str, size: int) -> list[Var]:
        """``array[0]`` … ``array[size − 1]`` as values read from the C argument."""
        return [Var(self, f"{array}[{i}]", -1) for i in range(size)]


def _text(x: Any) -> str:
    if isinstance(x, Var):
        return x.name
    literal = c_number(float(x))
    return f"({literal})" if literal.startswith("-") else literal


def _is(x: Any, value: float) -> bool:
    return not isinstance(x, Var) and float(x) == value


class Var:
    """A double the C computes: arithmetic on it is recorded on its tape."""

    __slots__ = ("index", "name", "tape")

    def __init__(self, tape: Tape, name: str, index: int) -> None:
        self.tape, self.name, self.index = tape, name, index

    def _op(self, symbol: str, other: Any, reverse: bool = False) -> Var:
        a, b = (other, self) if reverse else (self, other)
        operands = tuple(x for x in (a, b) if isinstance(x, Var))
        return self.tape.record(f"{_text(a)} {symbol} {_text(b)}", operands)

    def __add__(self, other: Any) -> Any:
        return self if _is(other, 0.0) else self._op("+", other)

    def __radd__(self, other: Any) -> Any:
        return self if _is(other, 0.0) else self._op("+", other, reverse=True)

    def __sub__(self, other: Any) -> Any:
        return self if _is(other, 0.0) else self._op("-", other)

    def __rsub__(self, other: Any) -> Any:
        return -self if _is(other, 0.0) else self._op("-", other, reverse=True)

    def __mul__(self, other: Any) -> Any:
        if _is(other, 0.0):
            return 0.0
        if _is(other, 1.0):
            return self
        return -self if _is(other, -1.0) else self._op("*", other)

    def __rmul__(self, other: Any) -> Any:
        if _is(other, 0.0):
            return 0.0
        if _is(other, 1.0):
            return self
        return -self if _is(other, -1.0) else self._op("*", other, reverse=True)

    def __truediv__(self, other: Any) -> Any:
        return self if _is(other, 1.0) else self._op("/", other)

    def __rtruediv__(self, other: Any) -> Any:
        return self._op("/", other, reverse=True)

    def __neg__(self) -> Var:
        return self.tape.record(f"-{self.name}", (self,))

    def __pos__(self) -> Var:
        return self

    def cos(self) -> Var:  # np.cos on an object array element calls this
        return self.tape.record(f"cos({self.name})", (self,))

    def sin(self) -> Var:
        return self.tape.record(f"sin({self.name})", (self,))

    def __bool__(self) -> bool:
        raise TypeError("a kernel branched on a joint variable: it cannot be taped")


def straight_line(
    tape: Tape, outputs: Sequence[tuple[str, Any]], *, indent: str = "    "
) -> list[str]:
    """The live statements of ``tape`` (those the outputs need) and the output assignments."""
    live: set[int] = set()
    stack = [x.index for _, x in outputs if isinstance(x, Var) and x.index >= 0]
    while stack:
        k = stack.pop()
        if k in live:
            continue
        live.add(k)
        stack += [v.index for v in tape.lines[k][2] if v.index >= 0]
    lines = [f"{indent}const double {name} = {text};"
             for k, (name, text, _) in enumerate(tape.lines) if k in live]  # fmt: skip
    lines += [f"{indent}{target} = {_text(x)};" for target, x in outputs]
    return lines


def run(kernel: Callable[..., None], theta: Any, inputs: Sequence[Any], out_shape: tuple[int, ...],
        work_rows: int) -> Any:  # fmt: skip
    """``out`` of ``kernel(theta, *inputs, out, work)``, the inputs taped :class:`Var` s."""
    out = np.zeros(out_shape, dtype=object)
    work = np.zeros((work_rows, int(theta[0])), dtype=object)
    kernel(theta, *inputs, out, work)
    return out


def trace(kernel: Callable[..., None], theta: Any, arrays: Sequence[tuple[str, int]],
          out_shape: tuple[int, ...], work_rows: int) -> tuple[Tape, Any]:  # fmt: skip
    """Run ``kernel(theta, *inputs, out, work)`` on taped inputs; the tape and ``out``."""
    tape = Tape()
    inputs = [np.array(tape.inputs(name, size), dtype=object) for name, size in arrays]
    return tape, run(kernel, theta, inputs, out_shape, work_rows)
