"""Leagues: every robust law tuned over the same uncertainty with the same budget, scored on the
same hold-out plants.

::

    from robustarm.workflows.league import league, load_league

    loaded = load_league("two_link_30pct.toml")   # checked before anything is made or run
    outcome = league(loaded, Path("out/l"))       # DIR/leaderboard.md, .html, league.json
    outcome.board["winner"]

The file format is in :mod:`robustarm.workflows.league.schema`; each entry is a tuning
(:mod:`robustarm.workflows.tune`) of the shared part and its own; the leaderboard's files are
described in :mod:`~robustarm.workflows.league.board`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.lazy import lazy_face

if TYPE_CHECKING:
    from robustarm.workflows.league.command import LeagueOutcome, LoadedLeague, league, load_league
    from robustarm.workflows.league.shipped import resolve_league, shipped_leagues

_HOMES: dict[str, str] = {
    "LeagueOutcome": "robustarm.workflows.league.command",
    "LoadedLeague": "robustarm.workflows.league.command",
    "league": "robustarm.workflows.league.command",
    "load_league": "robustarm.workflows.league.command",
    "resolve_league": "robustarm.workflows.league.shipped",
    "shipped_leagues": "robustarm.workflows.league.shipped",
}

__all__ = ["LeagueOutcome", "LoadedLeague", "league", "load_league", "resolve_league",
           "shipped_leagues"]  # fmt: skip


lazy_face(__name__, _HOMES)
