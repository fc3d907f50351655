"""The league files shipped with robustarm (``robustarm/experiments/leagues/*.toml``)."""

from __future__ import annotations

from pathlib import Path

from robustarm.experiments import FOLDER, resolve_name, shipped_files

LEAGUES = FOLDER / "leagues"


def shipped_leagues() -> dict[str, Path]:
    """Name → path of every shipped league file."""
    return shipped_files(LEAGUES)


def resolve_league(name_or_path: str) -> Path:
    """A path as given, or the shipped league file of that name when no such file exists."""
    return resolve_name(LEAGUES, name_or_path)
