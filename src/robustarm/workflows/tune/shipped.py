"""The tuning files shipped with robustarm (``robustarm/experiments/tuning/*.toml``)."""

from __future__ import annotations

from pathlib import Path

from robustarm.experiments import FOLDER, resolve_name, shipped_files

TUNINGS = FOLDER / "tuning"


def shipped_tunings() -> dict[str, Path]:
    """Name → path of every shipped tuning file."""
    return shipped_files(TUNINGS)


def resolve_tuning(name_or_path: str) -> Path:
    """A path as given, or the shipped tuning file of that name when no such file exists."""
    return resolve_name(TUNINGS, name_or_path)
