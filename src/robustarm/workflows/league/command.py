"""``robustarm league``: every entry tuned over the same plants with the same budget, then scored
on the same hold-out plants; the leaderboard.

::

    from robustarm.workflows.league import load_league, league

    loaded = load_league("two_link.toml")       # every entry checked: nothing made or run yet
    outcome = league(loaded, Path("out/l"))     # DIR/leaderboard.md, .html, league.json, plots
    outcome.board["entries"][0]["name"]         # the winner

Order of work: the file and every entry's tuning file are checked before DIR is made; then
each entry in the file's order is tuned (``robustarm tune``'s study, into
``DIR/entries/<name>/tune``) or, for a fixed design, taken as it is; its design is re-run on the
hold-out plants, its C written beside it, and ``entry.json`` written last. A league that is
stopped resumes (``resume=True``) at the entry it was in: the finished entries are kept, the
interrupted one is started again from its first trial — a study resumed mid-way would draw
other trials than one run whole, and the leaderboard would then depend on when it stopped.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError
from robustarm.output.folders import MARKER, prepare_output_root, write_marker
from robustarm.resources import json_text, read_text
from robustarm.workflows.league.schema import Entry, LeagueFile, read_league_file
from robustarm.workflows.tune.loaded import Tuning, check_tuning
from robustarm.workflows.tune.schema import parse_tuning

ENTRY_FILE = "entry.json"
LEAGUE_FILE = "league.toml"
# the per-plant hold-out values kept for the distributions and the Pareto plot
PER_PLANT = ("late_max_error", "late_rms_error", "max_torque", "control_effort",
             "torque_total_variation")  # fmt: skip


@dataclass(frozen=True)
class LoadedLeague:
    """A league file with each entry's tuning resolved and checked."""

    file: LeagueFile
    tunings: tuple[Tuning, ...]


@dataclass(frozen=True)
class LeagueOutcome:
    folder: Path
    board: dict[str, Any]
    entries_run: int


def load_league(path: str | Path, overrides: tuple[str, ...] = ()) -> LoadedLeague:
    """Read and check a league file and every entry's tuning (ConfigError: one line)."""
    file = read_league_file(path, overrides)
    tunings = []
    for entry in file.entries:
        where = f"{path}: entry {entry.name!r}"
        try:
            parsed = parse_tuning(entry.table, folder=file.folder, default_name=entry.slug,
                                  scored_only=not entry.tuned)  # fmt: skip
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        tunings.append(check_tuning(parsed, where))
    joints = {t.joints for t in tunings}
    if len(joints) != 1:
        raise ConfigError(f"{path}: the entries' arms have {sorted(joints)} joints: a league "
                          "compares laws on one arm")  # fmt: skip
    objective = tunings[0].file.objectives[0]
    if objective.direction != "minimize":
        raise ConfigError(f"{path}: objectives: the leaderboard ranks the smallest first; "
                          "expected direction = \"minimize\"")  # fmt: skip
    return LoadedLeague(file, tuple(tunings))


def _fingerprint(loaded: LoadedLeague) -> str:
    """What the league is made of: its file, each entry's resolved tuning table and the bytes
    of every file those name (the uncertainty campaign, the bases), so that a league is not
    resumed over plants that changed under it (identify run again, another folder)."""
    import json

    digest = hashlib.sha256(loaded.file.text.encode())
    for entry in loaded.file.entries:
        digest.update(json.dumps(entry.table, sort_keys=True, default=str).encode())
        for key in ("uncertainty", "base"):
            value = entry.table.get(key)
            if isinstance(value, str) and Path(value).is_file():
                digest.update(Path(value).read_bytes())
    return digest.hexdigest()[:32]


FINGERPRINT = ".league-fingerprint"


def _write(path: Path, text: str) -> None:
    partial = path.with_name(f".{path.name}.partial-{os.getpid()}")
    partial.write_text(text, encoding="utf-8")
    os.replace(partial, path)


def _c_files(design: Path, folder: Path, name: str) -> str:
    """The design's controller as C (the header and source ``robustarm export`` writes) into
    ``folder``; what was written, or why nothing could be."""
    from robustarm import __version__
    from robustarm.codegen.controller import controller_library
    from robustarm.codegen.source import Provenance
    from robustarm.config import load_experiment
    from robustarm.config.builders import build

    try:
        experiment = build(load_experiment(design))
        origin = Provenance(experiment=experiment.config.name, version=__version__,
                            date="(a league entry)", dt_control=experiment.options.dt_control,
                            notes=f"league entry {name}")  # fmt: skip
        lib = controller_library(experiment.controller, experiment.config.name, origin)
    except ConfigError as exc:
        return f"not exported: {exc}"
    folder.mkdir(exist_ok=True)
    _write(folder / lib.header_name, lib.header)
    _write(folder / lib.source_name, lib.source)
    return f"c/{lib.header_name}, c/{lib.source_name}"


def _run_entry(entry: Entry, tuning: Tuning, folder: Path, *, threads: int,
               cluster: str | None) -> dict[str, Any]:  # fmt: skip
    """Tune (or take) one entry, score it on the hold-out plants; its entry.json record."""
    import tomli_w

    from robustarm.workflows.tune.command import tune
    from robustarm.workflows.tune.objective import plant_values
    from robustarm.workflows.tune.plants import evaluate
    from robustarm.workflows.tune.scoring import holdout_report
    from robustarm.workflows.tune.write import best_experiment

    folder.mkdir(parents=True)
    _write(folder / "tuning.toml", tomli_w.dumps(entry.table))
    params: dict[str, Any] | None = None
    trials: dict[str, Any] | None = None
    feasible_trial = True
    if entry.tuned:
        outcome = tune(tuning, folder / "tune", threads=threads, quiet=True, cluster=cluster)
        params, trials = outcome.report["best_params"], outcome.report["trials"]
        if params is None:  # no trial met every constraint on the tuning plants: the start
            feasible_trial = False
            start = outcome.report["start"]
            params = start["params"] if start and start["params"] else None
    notes = None if params else (f"The starting design of the league entry {entry.name!r}"
                                 + ("." if not entry.tuned else ": no trial met every "
                                    "constraint on the tuning plants."))  # fmt: skip
    design = best_experiment(tuning, params, notes=notes)
    _write(folder / "design.toml", design)
    file = tuning.file
    held = evaluate(tuning.plants(holdout=True), tuning.design(params), threads=threads)
    report = holdout_report(held, file.objectives, file.constraints)
    objective = file.objectives[0]
    per_plant = {m: plant_values(held.metrics, held.diverged, m).tolist()
                 for m in PER_PLANT if m in held.metrics}  # fmt: skip
    per_plant["objective"] = plant_values(held.metrics, held.diverged, objective.metric,
                                          objective.joints).tolist()  # fmt: skip
    record = {
        "name": entry.name,
        "folder": f"entries/{entry.slug}",
        "tuned": entry.tuned,
        "controller": tuning.campaign.points[0].table.get("controller", {}).get("type"),
        "trials": trials,
        "feasible_trial": feasible_trial,
        "params": params,
        "holdout": report,
        "per_plant": per_plant,
        "c": _c_files(folder / "design.toml", folder / "c", entry.name),
    }
    text = json_text(record)
    _write(folder / ENTRY_FILE, text)
    import json

    return dict(json.loads(text))  # as a resumed league reads it back (inf and NaN as null)


def _open(folder: Path, loaded: LoadedLeague, *, resume: bool) -> None:
    """Make DIR, or, resuming, check that it holds this league (its file and what it reads
    unchanged)."""
    recorded, stamp = folder / LEAGUE_FILE, folder / FINGERPRINT
    mine = _fingerprint(loaded)
    if resume and recorded.is_file():
        theirs = read_text(stamp, what="the league's fingerprint") if stamp.is_file() else ""
        if theirs.strip() != mine:
            raise ConfigError(f"--out {folder}: holds a league made from another file, other "
                              "--set values or other plants (a campaign or base file changed); "
                              "resume it with the same ones, or choose a new folder")  # fmt: skip
        return
    if folder.exists() and (recorded.exists() or (folder / "entries").exists()):
        raise ConfigError(f"--out {folder}: holds a league already; pass --resume to finish it "
                          "(with the file it was made from), or choose a new folder")  # fmt: skip
    prepare_output_root(folder, kind="league")
    _write(recorded, loaded.file.text)
    _write(stamp, mine + "\n")


def league(loaded: LoadedLeague | str | Path, out: str | Path, *, resume: bool = False,
           threads: int | None = None, quiet: bool = False, cluster: str | None = None,
           ) -> LeagueOutcome:  # fmt: skip
    """Run the league into ``out`` and write its leaderboard; ``resume``: finish a stopped one
    (its finished entries kept, the entry it was in started again)."""
    from robustarm.output.progress import bar as progress_bar
    from robustarm.workflows.league.board import write_board

    if not isinstance(loaded, LoadedLeague):
        loaded = load_league(loaded)
    out = Path(out)
    threads = threads or os.cpu_count() or 1
    if cluster is not None:
        from robustarm.workflows.campaign.executors import DaskExecutor

        DaskExecutor(cluster).check()  # an unreachable cluster: refused before DIR is made
    _open(out, loaded, resume=resume)
    records, ran = [], 0
    bar = None if quiet else progress_bar(total=len(loaded.file.entries), desc="league",
                                          unit="entry")  # fmt: skip
    try:
        for entry, tuning in zip(loaded.file.entries, loaded.tunings, strict=True):
            folder = out / "entries" / entry.slug
            done = folder / ENTRY_FILE
            if done.is_file():
                import json

                records.append(json.loads(read_text(done, what="an entry's record")))
            else:
                if folder.exists():  # the entry a stopped league was in: DIR is this league's
                    shutil.rmtree(folder)
                if bar is not None:
                    bar.set_postfix_str(entry.name)
                records.append(_run_entry(entry, tuning, folder, threads=threads,
                                          cluster=cluster))  # fmt: skip
                ran += 1
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    first = loaded.tunings[0]
    board, written = write_board(loaded.file, first.file, records, out,
                                 plants=first.plants().n_plants,
                                 holdout=first.plants(holdout=True).n_plants)  # fmt: skip
    write_marker(out, [LEAGUE_FILE, FINGERPRINT, *written, "entries"], "league")
    if not quiet:
        print((out / "leaderboard.md").read_text(encoding="utf-8"), file=sys.stdout)
    return LeagueOutcome(out, board, ran)


__all__ = [
    "ENTRY_FILE",
    "LEAGUE_FILE",
    "MARKER",
    "LeagueOutcome",
    "LoadedLeague",
    "league",
    "load_league",
]  # fmt: skip
