"""The tuning files shipped with robustarm (``robustarm/experiments/tuning/*.toml``)."""

from __future__ import annotations

from pathlib import Path

from robustarm.experiments import FOLDER

TUNINGS = FOLDER / "tuning"


def shipped_tunings() -> dict[str, Path]:
    """Name → path of every shipped tuning file."""
    return {p.stem: p for p in sorted(TUNINGS.glob("*.toml"))}


def resolve_tuning(name_or_path: str) -> Path:
    """A path as given, or the shipped tuning file of that name when no such file exists."""
    path = Path(name_or_path)
    if path.exists():
        return path
    stem = path.stem if path.suffix == ".toml" else name_or_path
    return shipped_tunings().get(stem, path)
