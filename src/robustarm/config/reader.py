"""Reading TOML tables into the schema: each key checked against its annotation, and a message
that names the key, the value and what was expected when it does not fit."""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from collections.abc import Hashable
from typing import Any, Literal, Union

from robustarm.config.errors import ConfigError, shown
from robustarm.config.expressions import ExpressionError, parse_number


def _describe(annotation: Any) -> str:
    origin = typing.get_origin(annotation)
    if annotation is float:
        return "a number"
    if annotation is bool:
        return "true or false"
    if annotation is int:
        return "an integer"
    if annotation is str:
        return "a string"
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(annotation))
    if origin is tuple:
        inner = typing.get_args(annotation)[0]
        return (
            "a matrix (list of lists of numbers)"
            if typing.get_origin(inner) is tuple
            else ("a list of numbers")
        )
    if origin is dict:
        return "a table of numbers"
    if dataclasses.is_dataclass(annotation):
        return "a table"
    if origin in (Union, types.UnionType):
        return " or ".join(_describe(a) for a in typing.get_args(annotation) if a is not type(None))
    return str(annotation)


def _is_matrix(annotation: Any) -> bool:
    args = typing.get_args(annotation)
    return (
        typing.get_origin(annotation) is tuple
        and bool(args)
        and typing.get_origin(args[0]) is tuple
    )


MAX_INTEGER = 2**63 - 1  # an integer key's bound (a seed, a count): what NumPy can hold


def _number(value: Any, path: str) -> float:
    if isinstance(value, bool):
        raise ConfigError(f"{path} = {shown(value)}: expected a number, got a boolean")
    if isinstance(value, int | float):
        try:
            number = float(value)  # a 401-digit integer overflows here
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise ConfigError(f"{path} = {shown(value)}: expected a finite number")
        return number
    if isinstance(value, str):
        try:
            return parse_number(value)
        except ExpressionError as exc:
            raise ConfigError(f"{path} = {shown(value)}: expected a number ({exc})") from None
    raise ConfigError(f"{path} = {shown(value)}: expected a number, got {type(value).__name__}")


def _value(annotation: Any, value: Any, path: str) -> Any:
    origin = typing.get_origin(annotation)
    if origin in (Union, types.UnionType):
        options = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(options) == 1:
            return _value(options[0], value, path)
        if all(dataclasses.is_dataclass(a) for a in options):
            return _tagged(options, value, path)
        if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
            # A list of lists can only be meant as a matrix: its errors explain it best.
            matrices = [o for o in options if _is_matrix(o)]
            if len(matrices) == 1:
                return _value(matrices[0], value, path)
        errors = []
        for option in options:
            try:
                return _value(option, value, path)
            except ConfigError as exc:
                errors.append(str(exc))
        # The option that got deepest into the value (longest key path) explains it best.
        deepest = max(errors, key=lambda message: len(message.split(" ", 1)[0]))
        if deepest.split(" ", 1)[0] != path:
            raise ConfigError(deepest)
        raise ConfigError(f"{path} = {shown(value)}: expected {_describe(annotation)}")
    if annotation is float:
        return _number(value, path)
    if annotation is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{path} = {shown(value)}: expected true or false")
        return value
    if annotation is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{path} = {shown(value)}: expected an integer")
        if abs(value) > MAX_INTEGER:
            raise ConfigError(f"{path} = {shown(value)}: expected an integer of at most 2**63 - 1")
        return value
    if annotation is str:
        if not isinstance(value, str):
            raise ConfigError(f"{path} = {shown(value)}: expected a string")
        return value
    if origin is Literal:
        choices = typing.get_args(annotation)
        if value not in choices:
            raise ConfigError(f"{path} = {shown(value)}: expected {_describe(annotation)}")
        return value
    if origin is tuple:
        if not isinstance(value, list):
            raise ConfigError(f"{path} = {shown(value)}: expected {_describe(annotation)}")
        inner = typing.get_args(annotation)[0]
        items = tuple(_value(inner, v, f"{path}[{i}]") for i, v in enumerate(value))
        if typing.get_origin(inner) is tuple and len({len(row) for row in items}) > 1:
            lengths = ", ".join(str(len(row)) for row in items)
            raise ConfigError(
                f"{path} = {shown(value)}: expected a matrix, rows of equal length (the rows have "
                f"{lengths} values)"
            )
        return items
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{path} = {shown(value)}: expected a table of numbers")
        return {str(k): _number(v, f"{path}.{k}") for k, v in value.items()}
    if dataclasses.is_dataclass(annotation):
        return parse_section(typing.cast(type, annotation), value, path)
    raise TypeError(f"no reader for {annotation!r}")  # a schema bug, not a user error


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    """The resolved annotations of a schema class, once: resolving them costs ~0.1 ms a class,
    which dominated a campaign's per-run set-up (thousands of configs parsed)."""
    return typing.get_type_hints(cls)


def _tagged(options: list[Any], value: Any, path: str) -> Any:
    """A table whose ``type`` key picks one of several dataclasses."""
    tags = {typing.get_args(_hints(o)["type"])[0]: o for o in options}
    if not isinstance(value, dict):
        raise ConfigError(f"{path} = {shown(value)}: expected a table with a 'type' key")
    if "type" not in value:
        raise ConfigError(f"{path}.type is missing: expected one of {', '.join(map(repr, tags))}")
    if not isinstance(value["type"], str) or value["type"] not in tags:
        raise ConfigError(
            f"{path}.type = {shown(value['type'])}: expected one of {', '.join(map(repr, tags))}"
        )
    return parse_section(tags[value["type"]], value, path)


def _frozen(value: Any) -> Hashable:
    """A TOML value as a key: every type kept (true, 1 and 1.0 are three different values)."""
    if isinstance(value, dict):
        return ("table", tuple((k, _frozen(v)) for k, v in value.items()))
    if isinstance(value, list):
        return ("list", tuple(_frozen(v) for v in value))
    return (type(value).__name__, value)


# Parsed tables by content. A campaign or a tuning parses thousands of experiments that differ
# in a few numbers; their other tables ([controller], [trajectory], ...) are read once. The
# configs are frozen, so one parsed table serves them all; only what parsed without error is kept.
_PARSED: dict[tuple[type, Hashable], Any] = {}
_PARSED_MAX = 4096


def parse_section(cls: type, table: Any, path: str = "") -> Any:
    """Read a TOML table into the dataclass ``cls``; unknown or missing keys are errors."""
    if not isinstance(table, dict) or not path or "." in path:  # an experiment's own tables
        return _parse_section(cls, table, path)
    key = (cls, _frozen(table))
    if key not in _PARSED:
        if len(_PARSED) >= _PARSED_MAX:
            _PARSED.clear()
        _PARSED[key] = _parse_section(cls, table, path)
    return _PARSED[key]


def _parse_section(cls: type, table: Any, path: str) -> Any:
    where = path or "the file"
    if not isinstance(table, dict):
        raise ConfigError(f"{where} = {shown(table)}: expected a table")
    hints = _hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(table) - set(fields))
    if unknown:
        key = f"{path}.{unknown[0]}" if path else unknown[0]
        raise ConfigError(
            f"{key}: unknown key in {where}; expected one of {', '.join(sorted(fields))}"
        )
    values = {}
    for name, f in fields.items():
        key = f"{path}.{name}" if path else name
        if name in table:
            values[name] = _value(hints[name], table[name], key)
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{key} is missing: expected {_describe(hints[name])}")
    try:
        return cls(**values)
    except ConfigError:
        raise
    except ValueError as exc:  # a domain class's own check, e.g. Disturbance's: "omega = ..."
        raise ConfigError(f"{path}.{exc}" if path else str(exc)) from None
