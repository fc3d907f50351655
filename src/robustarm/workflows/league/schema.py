"""League files: the typed schema of ``robustarm league FILE`` and its reader.

A league file is TOML. Everything but ``[[entries]]`` is shared by every entry — the plants,
the conditions, the budget, the scoring — so the entries differ only in their law::

    name = "two_link_30pct"
    notes = "..."
    uncertainty = "seed_uncertain_30pct"   # a campaign file or a shipped campaign's name: the
                                           # set of plants (as a tuning file's uncertainty)
    samples = 16          # tuning plants a trial, the same plants for every entry
    holdout = 200         # hold-out plants every entry is scored on, the same for every entry
    seed = 2024           # the plants' and the samplers' seed: the league is its file
    trials = 60           # the budget of every tuned entry (trials, not seconds: a time budget
                          # would make the leaderboard depend on the machine)
    sampler = "tpe"       # optional, as in tuning files

    [set]                 # the conditions, for every entry (after the entry's own): sensors,
    "plant.sensors.noise_q" = 1e-4        # drives, the delay, torque limits, t_final ...
    [[distributions]]     # optional inline uncertainty, as in tuning files

    [[objectives]]        # exactly one: the leaderboard's order
    metric = "late_max_error"
    statistic = "p95"
    [[constraints]]       # optional, as in tuning files: an entry that breaks one on the
    metric = "diverged"   # hold-out plants ranks after every entry that meets them all
    max = 0
    at = "every"

    [[entries]]           # a law with its tuning space ...
    name = "robust"
    base = "seed_adaptive_k1000_eps007"   # the entry's starting design (an experiment)
    set = { "controller.vdot_source" = "difference" }   # the entry's own overrides
    replace = { controller = { type = "adrc", omega_c = [8, 8], omega_o = [40, 40] } }
    [[entries.parameters]]                # as a tuning file's [[parameters]]
    type = "natural"
    omega_n = [2, 40]
    zeta = [0.4, 3]

    [[entries]]           # ... or a fixed design, scored as it is (no parameters)
    name = "seed design"
    base = "seed_adaptive_k1000_eps007"

Each entry becomes a tuning file (``DIR/entries/<name>/tuning.toml``, runnable by ``robustarm
tune`` on its own) made of the shared part and the entry's; the file is checked whole, every
entry at both ends of its ranges, before DIR is made.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError, read_overridden

SHARED = ("name", "notes", "uncertainty", "samples", "holdout", "seed", "trials", "sampler",
          "set", "distributions", "objectives", "constraints", "controller_model",
          "variants_as_plants")  # fmt: skip
ENTRY_KEYS = ("name", "base", "set", "replace", "parameters", "notes")
MAX_ENTRIES = 64


@dataclass(frozen=True)
class Entry:
    """One entry: its name, its folder's name, its tuning-file table, whether it is tuned."""

    name: str
    slug: str
    table: dict[str, Any]
    tuned: bool


@dataclass(frozen=True)
class LeagueFile:
    """A league file read: its name, notes, entries, the shared table and the file's text."""

    name: str
    notes: str
    folder: Path
    entries: tuple[Entry, ...]
    shared: dict[str, Any]
    text: str


def _slug(name: str) -> str:
    """A folder name for an entry (letters, digits, ``_-.``; never ``.`` or ``..``)."""
    slug = re.sub(r"\.{2,}", ".", re.sub(r"[^A-Za-z0-9_.-]+", "_", name)).strip("._-") or "entry"
    return slug[:60]


def _anchored(value: Any, folder: Path) -> Any:
    """A file named relative to the league file, or else to the current folder (a shipped
    league names the outputs of the commands its notes give), made absolute; a shipped name
    stays a name. The entry's tuning file lives in DIR/entries/, elsewhere."""
    if isinstance(value, str) and value and not Path(value).is_absolute():
        for candidate in (folder / value, Path.cwd() / value):
            if candidate.is_file():
                return str(candidate.resolve())
    return value


def _entry_table(shared: dict[str, Any], entry: dict[str, Any], league: str, folder: Path,
                 k: int) -> Entry:  # fmt: skip
    where = f"entries[{k}]"
    unknown = sorted(set(entry) - set(ENTRY_KEYS))
    if unknown:
        raise ConfigError(f"{where}.{unknown[0]}: unknown key; expected one of "
                          + ", ".join(ENTRY_KEYS))  # fmt: skip
    name = entry.get("name")
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{where}.name: expected the entry's name (a string)")
    if len(name) > 80 or not name.isprintable():
        raise ConfigError(f"{where}.name = {name[:40]!r}: expected a name on one line of at "
                          "most 80 printable characters (it heads a table row)")  # fmt: skip
    if not isinstance(entry.get("base"), str) or not entry["base"]:
        raise ConfigError(f"{where}.base ({name!r}): expected the entry's starting experiment "
                          "(a bundled experiment's name or a file)")  # fmt: skip
    for key in ("set", "replace"):
        if not isinstance(entry.get(key, {}), dict):
            raise ConfigError(f"{where}.{key} ({name!r}): expected a table")
    parameters = entry.get("parameters", [])
    if not (isinstance(parameters, list) and all(isinstance(p, dict) for p in parameters)):
        raise ConfigError(f"{where}.parameters ({name!r}): expected [[entries.parameters]] tables")
    own_set, league_set = entry.get("set", {}), shared.get("set", {})
    both = sorted(set(own_set) & set(league_set))
    if both:
        raise ConfigError(f"{where}.set ({name!r}) sets {both[0]!r}, which the league's [set] "
                          "sets for every entry: the conditions are the same for all")  # fmt: skip
    table = {k: v for k, v in shared.items() if k not in ("name", "notes", "set")}
    if "uncertainty" in table:
        table["uncertainty"] = _anchored(table["uncertainty"], folder)
    table |= {
        # at most 30 + 1 + 30 characters: the design is named <this>_best, and an experiment's
        # name (a folder's, a C prefix's) has 100 at most
        "name": f"{league[:30].rstrip('._-')}_{_slug(name)[:30].rstrip('._-')}",
        "notes": entry.get("notes", f"Entry {name!r} of the league {league!r}."),
        "base": _anchored(entry["base"], folder),
        "set": {**own_set, **league_set},
    }
    if entry.get("replace"):
        table["replace"] = entry["replace"]
    if parameters:
        table["parameters"] = parameters
    return Entry(name=name, slug=_slug(name), table=table, tuned=bool(parameters))


def parse_league(table: dict[str, Any], *, folder: Path, default_name: str, text: str = ""
                 ) -> LeagueFile:  # fmt: skip
    """A league file's raw table read; ConfigError (one line) names what is wrong and where."""
    unknown = sorted(set(table) - set(SHARED) - {"entries"})
    if unknown:
        raise ConfigError(f"{unknown[0]}: unknown key in the league file; expected one of "
                          + ", ".join(sorted((*SHARED, "entries"))))  # fmt: skip
    if "uncertainty" not in table and "distributions" not in table:
        raise ConfigError("uncertainty: expected the set of plants every entry is tuned and "
                          "scored on (a campaign file, a shipped campaign's name, or "
                          "[[distributions]])")  # fmt: skip
    objectives = table.get("objectives")
    if not isinstance(objectives, list) or len(objectives) != 1:
        raise ConfigError("objectives: expected exactly one [[objectives]] table: the "
                          "leaderboard's order")  # fmt: skip
    if "timeout" in table:
        raise ConfigError("timeout: a league's budget is trials (a time budget would make the "
                          "leaderboard depend on the machine)")  # fmt: skip
    entries = table.get("entries")
    if not (isinstance(entries, list) and entries and all(isinstance(e, dict) for e in entries)):
        raise ConfigError("entries: expected at least one [[entries]] table (name, base, "
                          "parameters)")  # fmt: skip
    if len(entries) > MAX_ENTRIES:
        raise ConfigError(f"entries: {len(entries)} entries; expected at most {MAX_ENTRIES}")
    if not isinstance(table.get("set", {}), dict):
        raise ConfigError("set: expected a table of KEY = VALUE")
    name = table.get("name", default_name)
    if not isinstance(name, str) or not name or len(name) > 80 or not name.isprintable():
        raise ConfigError(f"name = {str(name)[:40]!r}: expected the league's name, a string on "
                          "one line of at most 80 printable characters")  # fmt: skip
    shared = {k: v for k, v in table.items() if k != "entries"}
    made = [_entry_table(shared, e, _slug(name), folder, k) for k, e in enumerate(entries)]
    slugs = [e.slug.casefold() for e in made]  # "PD" and "pd": one folder where case folds
    twice = sorted({s for s in slugs if slugs.count(s) > 1})
    if twice:
        raise ConfigError(f"entries: two entries are named {twice[0]!r} (as a folder name); "
                          "give each its own name")  # fmt: skip
    notes = table.get("notes", "")
    return LeagueFile(name=name, notes=notes if isinstance(notes, str) else "", folder=folder,
                      entries=tuple(made), shared=shared, text=text)  # fmt: skip


def read_league_file(path: str | Path, overrides: tuple[str, ...] = ()) -> LeagueFile:
    """Read a league file (``overrides``: ``KEY=VALUE`` on its table, as ``--set`` does)."""
    path = Path(path)
    text, table = read_overridden(path, "league file", overrides)
    try:
        return parse_league(table, folder=path.resolve().parent, default_name=path.stem,
                            text=text)  # fmt: skip
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
