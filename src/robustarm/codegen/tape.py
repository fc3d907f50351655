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
        self.statements: dict[int, str] = {}  # line -> its C where it is a call, not a value
        self.sizes: dict[str, int] = {}  # input array -> its length
        self._seen: dict[str, Var] = {}

    def record(self, text: str, operands: tuple[Var, ...]) -> Var:
        known = self._seen.get(text)
        if known is not None:
            return known
        var = Var(self, f"t{len(self.lines)}", len(self.lines))
        self.lines.append((var.name, text, operands))
        self._seen[text] = var
        return var

    def call(self, function: str, args: Sequence[Any], size: int) -> list[Var]:
        """``function(arg…, out)`` with ``out`` a new array of ``size`` doubles: its entries.

        An argument that is a C array read as it is (``q`` of ``q[0]`` … ``q[n − 1]``) is passed
        by name, any other is gathered into a local array first. A call recorded twice (the
        same function of the same values) is recorded once."""
        names, gathers, operands = [], [], []
        for k, arg in enumerate(args):
            values = list(np.ravel(np.asarray(arg, dtype=object)))
            operands += [v for v in values if isinstance(v, Var)]
            base = _whole_array(values)
            if base is not None and self.sizes.get(base) != len(values):
                base = None  # a part of an input array: gathered, not passed whole
            if base is None:
                base = f"a{k}"
                gathers.append(f"const double {base}[{len(values)}] = "
                               f"{{{', '.join(_text(v) for v in values)}}};")  # fmt: skip
            names.append(base)
        key = f"{function}({', '.join(names)}) | {' '.join(gathers)} | {size}"
        known = self._seen.get(key)
        if known is not None:
            return [Var(self, f"{known.name}[{i}]", known.index) for i in range(size)]
        index = len(self.lines)
        out = f"t{index}"
        head = Var(self, out, index)
        self.lines.append((out, key, tuple(operands)))
        self._seen[key] = head
        body = " ".join([*gathers, f"{function}({', '.join([*names, out])});"])
        self.statements[index] = f"double {out}[{size}];\n{{ {body} }}"
        return [Var(self, f"{out}[{i}]", index) for i in range(size)]

    def inputs(self, array: str, size: int) -> list[Var]:
        """``array[0]`` … ``array[size − 1]`` as values read from the C argument."""
        self.sizes[array] = size
        return [Var(self, f"{array}[{i}]", -1) for i in range(size)]


def _text(x: Any) -> str:
    if isinstance(x, Var):
        return x.name
    literal = c_number(float(x))
    return f"({literal})" if literal.startswith("-") else literal


def _whole_array(values: list[Any]) -> str | None:
    """``a`` where ``values`` are ``a[0]`` … ``a[m − 1]`` read from a C argument, else None."""
    if not values or not all(isinstance(v, Var) and v.index < 0 for v in values):
        return None
    base = values[0].name.partition("[")[0]
    return base if all(v.name == f"{base}[{i}]" for i, v in enumerate(values)) else None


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
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return self if _is(other, 0.0) else self._op("+", other)

    def __radd__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return self if _is(other, 0.0) else self._op("+", other, reverse=True)

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return self if _is(other, 0.0) else self._op("-", other)

    def __rsub__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return -self if _is(other, 0.0) else self._op("-", other, reverse=True)

    def __mul__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        if _is(other, 0.0):
            return 0.0
        if _is(other, 1.0):
            return self
        return -self if _is(other, -1.0) else self._op("*", other)

    def __rmul__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        if _is(other, 0.0):
            return 0.0
        if _is(other, 1.0):
            return self
        return -self if _is(other, -1.0) else self._op("*", other, reverse=True)

    def __truediv__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return self if _is(other, 1.0) else self._op("/", other)

    def __rtruediv__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        return self._op("/", other, reverse=True)

    def __neg__(self) -> Var:
        return self.tape.record(f"-{self.name}", (self,))

    def __pos__(self) -> Var:
        return self

    def cos(self) -> Var:  # np.cos on an object array element calls this
        return self.tape.record(f"cos({self.name})", (self,))

    def sin(self) -> Var:
        return self.tape.record(f"sin({self.name})", (self,))

    def sqrt(self) -> Var:  # np.sqrt
        return self.tape.record(f"sqrt({self.name})", (self,))

    def exp(self) -> Var:
        return self.tape.record(f"exp({self.name})", (self,))

    def tanh(self) -> Var:
        return self.tape.record(f"tanh({self.name})", (self,))

    def __abs__(self) -> Var:  # np.abs
        return self.tape.record(f"fabs({self.name})", (self,))

    def __pow__(self, other: Any) -> Any:
        if isinstance(other, np.ndarray):  # an array's own operator broadcasts
            return NotImplemented
        if _is(other, 2.0):  # NumPy's fast paths for arrays: x·x and sqrt, not pow
            return self._op("*", self)
        if _is(other, 0.5):
            return self.sqrt()
        return self.tape.record(f"pow({self.name}, {_text(other)})", _vars(self, other))

    # kernels.sign, clip, isfinite and where call these on recorded values (a branch becomes
    # a C conditional expression, with the NaN behaviour of NumPy's functions)
    def sign(self) -> Var:
        x = self.name  # + 0.0: np.sign(-0.0) is 0.0; NaN stays NaN
        return self.tape.record(f"({x} > 0.0 ? 1.0 : ({x} < 0.0 ? -1.0 : {x} + 0.0))", (self,))

    def clip(self, lo: Any, hi: Any) -> Var:
        # min(max(x, lo), hi) as NumPy: hi last (it wins where lo > hi), NaN passes
        x, a, b = self.name, _text(lo), _text(hi)
        low = self.tape.record(f"({x} < {a} ? {a} : {x})", _vars(self, lo))
        return self.tape.record(f"({low.name} > {b} ? {b} : {low.name})", _vars(low, hi))

    def isfinite(self) -> Var:
        return self.tape.record(f"(isfinite({self.name}) ? 1.0 : 0.0)", (self,))

    def where(self, a: Any, b: Any) -> Var:
        """``a`` where this flag is set (non-zero), else ``b``."""
        return self.tape.record(f"({self.name} != 0.0 ? {_text(a)} : {_text(b)})",
                                _vars(self, a, b))  # fmt: skip

    def __bool__(self) -> bool:
        raise TypeError("a kernel branched on a joint variable: it cannot be taped")

    def _compared(self, other: Any) -> Any:
        raise TypeError("a law compared a recorded value (a gain, a state, a measurement): a "
                        "comparison cannot be taped; use robustarm.kernels.where")  # fmt: skip

    __eq__ = __ne__ = __lt__ = __le__ = __gt__ = __ge__ = _compared
    __hash__ = object.__hash__


def _vars(*xs: Any) -> tuple[Var, ...]:
    return tuple(x for x in xs if isinstance(x, Var))


def _live(tape: Tape, outputs: Sequence[tuple[str, Any]]) -> set[int]:
    """The lines of ``tape`` that ``outputs`` need."""
    live: set[int] = set()
    stack = [x.index for _, x in outputs if isinstance(x, Var) and x.index >= 0]
    while stack:
        k = stack.pop()
        if k in live:
            continue
        live.add(k)
        stack += [v.index for v in tape.lines[k][2] if v.index >= 0]
    return live


def straight_line(
    tape: Tape, outputs: Sequence[tuple[str, Any]], *, indent: str = "    "
) -> list[str]:
    """The live statements of ``tape`` (those the outputs need) and the output assignments.

    An output that is an input read as it is, where that input is also a target (a state
    field moved to another), is copied first, so no assignment reads what another wrote."""
    live = _live(tape, outputs)
    lines = []
    for k, (name, text, _) in enumerate(tape.lines):
        if k in live:
            statement = tape.statements.get(k, f"const double {name} = {text};")
            lines += [f"{indent}{line}" for line in statement.split("\n")]
    targets = {target for target, _ in outputs}
    values = []
    for k, (_, x) in enumerate(outputs):
        if isinstance(x, Var) and x.index < 0 and x.name in targets:
            lines.append(f"{indent}const double copy{k} = {x.name};")
            values.append(f"copy{k}")
        else:
            values.append(_text(x))
    pairs = zip(outputs, values, strict=True)
    lines += [f"{indent}{target} = {value};" for (target, _), value in pairs]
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


def split(
    tape: Tape, outputs: Sequence[tuple[str, Any]], varying: str, *, indent: str = "    "
) -> tuple[list[str], list[str], int] | None:
    """The live statements of ``outputs`` in two parts: those that do not read the input array
    ``varying`` (the first part, which ends by storing the values the second reads in
    ``shared[0]`` … ``shared[size − 1]``), and the rest (which starts by reading them back).
    Each keeps the tape's order, and together they hold :func:`straight_line`'s statements,
    each once (not in its order: the first part's are moved ahead of the second's). Every
    statement is an assignment of a ``const double`` from values computed before it, with no
    side effect, so each computes the same value wherever it sits: the outputs are the same to
    the bit, and the first part serves any number of ``varying`` arrays. None where the tape
    holds a call (its array result is not one value to store)."""
    live = _live(tape, outputs)
    if any(k in tape.statements for k in live):
        return None
    reads = f"{varying}["
    later: set[int] = set()  # the lines that read `varying`, directly or through another
    for k in sorted(live):
        if any(v.name.startswith(reads) if v.index < 0 else v.index in later
               for v in tape.lines[k][2]):  # fmt: skip
            later.add(k)
    wanted = {v.index for k in later for v in tape.lines[k][2] if 0 <= v.index not in later}
    wanted |= {x.index for _, x in outputs if isinstance(x, Var) and 0 <= x.index not in later}
    slot = {k: j for j, k in enumerate(sorted(wanted))}
    first: list[str] = []
    second: list[str] = []
    for k, (name, text, _) in enumerate(tape.lines):
        if k in live:
            (second if k in later else first).append(f"{indent}const double {name} = {text};")
    first += [f"{indent}shared[{j}] = {tape.lines[k][0]};" for k, j in slot.items()]
    second[:0] = [f"{indent}const double {tape.lines[k][0]} = shared[{j}];"
                  for k, j in slot.items()]  # fmt: skip
    second += [f"{indent}{target} = {_text(x)};" for target, x in outputs]
    return first, second, len(slot)
