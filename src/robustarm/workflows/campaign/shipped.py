"""The campaigns shipped with robustarm (``robustarm/experiments/campaigns/*.toml``)."""

from __future__ import annotations

import tomllib
from pathlib import Path

from robustarm.experiments import FOLDER, resolve_name, shipped_files

CAMPAIGNS = FOLDER / "campaigns"


def shipped_campaigns() -> dict[str, Path]:
    """Name → path of every shipped campaign file."""
    return shipped_files(CAMPAIGNS)


def resolve_campaign(name_or_path: str) -> Path:
    """A path as given, or the shipped campaign of that name when no such file exists."""
    return resolve_name(CAMPAIGNS, name_or_path)


def is_campaign_file(name_or_path: str) -> bool:
    """Whether the name is a shipped campaign, or the path a TOML file with a ``base`` key (a
    campaign's base experiment; experiment files have no such key). Unreadable files are not
    campaigns: the experiment loader then reports them."""
    path = Path(name_or_path)
    if not path.exists():
        return name_or_path in shipped_campaigns() or path.stem in shipped_campaigns()
    try:
        return "base" in tomllib.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
