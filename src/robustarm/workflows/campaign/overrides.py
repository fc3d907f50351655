"""Apply a campaign's values to an experiment's raw table through ``config.apply_override``.

Campaign files hold TOML values, ``apply_override`` reads ``KEY=VALUE`` text (as ``--set``
does), so each value is written back as a TOML literal first: one code path, and a campaign
override means exactly what the same ``--set`` on the command line means.
"""

from __future__ import annotations

import json
import math
from typing import Any

from robustarm.config import ConfigError, apply_override


def toml_literal(value: Any) -> str:
    """``value`` (a TOML value: bool, int, float, str, list, table) as inline TOML text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # shortest round-trip form, valid TOML (1e-05, 0.07, -0.0)
    if isinstance(value, str):
        # JSON's escapes are a subset of TOML basic strings' (ensure_ascii=False avoids the
        # surrogate pairs TOML rejects).
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    if isinstance(value, dict):
        items = (f"{toml_literal(str(k))} = {toml_literal(v)}" for k, v in value.items())
        return "{" + ", ".join(items) + "}"
    raise TypeError(f"not a TOML value: {value!r}")


def apply(table: dict[str, Any], key: str, value: Any, where: str) -> None:
    """Set ``key`` (dotted) to ``value`` in ``table`` in place; ConfigError names ``where``."""
    try:
        apply_override(table, f"{key}={toml_literal(value)}")
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def format_value(value: Any) -> str:
    """A short display form: numbers as %g, everything else as TOML."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return f"{value:g}"
    return toml_literal(value)
