"""The campaigns shipped with robustarm (``robustarm/experiments/campaigns/*.toml``)."""

from __future__ import annotations

from pathlib import Path

from robustarm.experiments import FOLDER

CAMPAIGNS = FOLDER / "campaigns"


def shipped_campaigns() -> dict[str, Path]:
    """Name → path of every shipped campaign file."""
    return {p.stem: p for p in sorted(CAMPAIGNS.glob("*.toml"))}


def resolve_campaign(name_or_path: str) -> Path:
    """A path as given, or the shipped campaign of that name when no such file exists."""
    path = Path(name_or_path)
    if path.exists():
        return path
    stem = path.stem if path.suffix == ".toml" else name_or_path
    return shipped_campaigns().get(stem, path)
