"""The one error every bad experiment file or override raises."""

from __future__ import annotations

from robustarm.resources import ConfigError as ConfigError  # defined below every layer

SHOWN = 60  # characters of a value a message repeats: enough to recognise it, never a page


def shown(value: object, limit: int = SHOWN) -> str:
    """``repr(value)`` for a message, cut to ``limit`` characters with the full length said."""
    text = repr(value)
    if len(text) <= limit:
        return text
    return f"{text[:limit]}… ({len(text)} characters)"
