"""A small, safe parser for numeric expressions in experiment files, e.g. ``"pi/4 + 0.5"``.

Strings from users are data: this walks the syntax tree of an arithmetic expression and
evaluates only numbers, + − * / ** and parentheses, the constants ``pi`` and ``e``, and a few
functions of one argument. Anything else is rejected with a message; nothing is ever
``eval``-ed.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable

_CONSTANTS = {"pi": math.pi, "e": math.e, "tau": math.tau}
_FUNCTIONS: dict[str, Callable[[float], float]] = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "exp": math.exp,
    "log": math.log,
    "radians": math.radians,
}
_BINARY: dict[type[ast.operator], Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_MAX_LENGTH = 200


class ExpressionError(ValueError):
    """The text is not an arithmetic expression this parser accepts."""


def parse_number(text: str) -> float:
    """The value of an arithmetic expression such as ``"pi/4 + 0.5"`` or ``"radians(30)"``."""
    if len(text) > _MAX_LENGTH:
        raise ExpressionError(f"expression longer than {_MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"{text!r} is not an arithmetic expression") from exc
    try:
        value = _evaluate(tree.body)
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ExpressionError(f"{text!r} cannot be evaluated: {exc}") from exc
    if not isinstance(value, float):  # e.g. (-1)**0.5 is complex in Python
        raise ExpressionError(f"{text!r} is not a real number")
    if not math.isfinite(value):
        raise ExpressionError(f"{text!r} is not finite")
    return value


def _evaluate(node: ast.expr) -> float:
    if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
        if isinstance(node.value, bool):
            raise ExpressionError("booleans are not numbers here")
        return float(node.value)
    if isinstance(node, ast.Name) and node.id in _CONSTANTS:
        return _CONSTANTS[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        value = _evaluate(node.operand)
        return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left, right = _evaluate(node.left), _evaluate(node.right)
        if isinstance(node.op, ast.Pow) and abs(right) > 64:
            raise ExpressionError("exponents above 64 are not accepted")
        return _BINARY[type(node.op)](left, right)
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in _FUNCTIONS
        and len(node.args) == 1
        and not node.keywords
    ):
        return float(_FUNCTIONS[node.func.id](_evaluate(node.args[0])))
    allowed = ", ".join(sorted(_CONSTANTS) + [f"{f}()" for f in sorted(_FUNCTIONS)])
    raise ExpressionError(
        f"unsupported element {ast.unparse(node)!r}: expected numbers, + - * / **, "
        f"parentheses, {allowed}"
    )
