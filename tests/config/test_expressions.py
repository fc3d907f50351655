from __future__ import annotations

import math

import pytest

from robustarm.config.expressions import ExpressionError, parse_number


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("pi/4", math.pi / 4),
        ("pi/4 + 0.5", math.pi / 4 + 0.5),
        ("-2**3", -8.0),
        ("sqrt(2) * cos(0)", math.sqrt(2)),
        ("radians(90)", math.pi / 2),
        ("1e-3", 1e-3),
    ],
)
def test_arithmetic(text: str, value: float) -> None:
    assert parse_number(text) == pytest.approx(value)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "pi.real",
        "open('x')",
        "[1, 2]",
        "x + 1",
        "2**1000",
        "1/0",
        "lambda: 1",
        "sqrt(2, 3)",
        "'a' * 3",
        "1 if 1 else 2",
        "(-1)**0.5",
        "True",
    ],
)
def test_everything_else_is_rejected(text: str) -> None:
    with pytest.raises(ExpressionError):
        parse_number(text)
