"""A campaign folder on disk: the manifest, one Parquet part per finished chunk, the table.

Layout::

    DIR/campaign.json      the resolved campaign (plain JSON) and its fingerprint
    DIR/campaign.toml      the campaign file as given, for the record
    DIR/parts/part-<first run>-<last run>.parquet   one per finished chunk
    DIR/results.parquet    every finished run, sorted by run (results.csv on request)
    DIR/failures.json      chunks that failed every attempt (absent when none did)

Every file is written under a temporary name and renamed into place (``os.replace``), so a
killed campaign leaves whole parts or none; a part on disk is a chunk done.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa  # type: ignore[import-untyped]
import pyarrow.csv as pa_csv  # type: ignore[import-untyped]
import pyarrow.parquet as pq  # type: ignore[import-untyped]

from robustarm.config import ConfigError
from robustarm.metrics import METRIC_NAMES
from robustarm.resources import InputError, data_limit, json_text, read_text, regular_file
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.worker import ID_COLUMNS, LAST_COLUMNS, Row

MANIFEST = "campaign.json"
SOURCE = "campaign.toml"
PARTS = "parts"
TABLE = "results.parquet"
CSV = "results.csv"
FAILURES = "failures.json"
FORMAT = 1  # of campaign.json


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())  # on disk before it is named: a crash leaves whole files only
    os.replace(tmp, path)


def _write_table_atomic(path: Path, table: pa.Table, *, csv: bool = False) -> None:
    sink = pa.BufferOutputStream()
    if csv:
        pa_csv.write_csv(table, sink)
    else:
        pq.write_table(table, sink)
    _write_atomic(path, sink.getvalue().to_pybytes())


def _first_difference(old: Any, new: Any, path: str = "") -> str:
    """The first key path where two JSON values differ, for a readable refusal."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in [*old, *(k for k in new if k not in old)]:
            if old.get(key) != new.get(key):
                return _first_difference(old.get(key), new.get(key), f"{path}.{key}".lstrip("."))
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            if a != b:
                return _first_difference(a, b, f"{path}[{i}]")
    return f"{path or 'the campaign'}: {json.dumps(old)[:80]} then, now {json.dumps(new)[:80]}"


def read_manifest(folder: Path) -> dict[str, Any]:
    path = Path(folder) / MANIFEST
    if not (path.exists() or path.is_symlink()):
        raise ConfigError(f"{folder}: not a campaign folder (no {MANIFEST})")
    try:
        data = json.loads(read_text(path, what="the campaign manifest"))
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise ConfigError(f"{path}: format {found!r}, expected {FORMAT} (not robustarm's manifest)")
    if not isinstance(data.get("campaign"), dict):
        raise ConfigError(f"{path}: no campaign in it (not robustarm's manifest, or damaged)")
    return data


def read_campaign(folder: Path) -> Campaign:
    """The resolved campaign recorded in a campaign folder."""
    path = Path(folder) / MANIFEST
    try:
        return Campaign.from_json(read_manifest(folder)["campaign"])
    except ConfigError:
        raise
    except (KeyError, TypeError, ValueError) as exc:  # a manifest edited by hand
        raise ConfigError(f"{path}: its campaign cannot be read ({exc!r}); damaged?") from None


def _manifest_bytes(campaign: Campaign) -> bytes:
    data = {"format": FORMAT, "fingerprint": campaign.fingerprint(), "campaign": campaign.to_json()}
    return json_text(data).encode("utf-8")


def prepare(folder: Path, campaign: Campaign, *, resume: bool) -> set[int]:
    """Create or reopen a campaign folder; the runs already done. ConfigError if it holds
    another campaign, or this one without ``resume``."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {folder}: exists and is not a folder")
    if (folder / MANIFEST).exists():
        stored = read_manifest(folder)
        done = done_runs(folder)
        if not resume:
            raise ConfigError(
                f"--out {folder}: holds a campaign already ({len(done)} of "
                f"{Campaign.from_json(stored['campaign']).n_runs} runs done); pass --resume "
                "to continue it, or choose a new folder"
            )
        if stored["fingerprint"] != campaign.fingerprint():
            old = Campaign.from_json(stored["campaign"]).results_part()
            raise ConfigError(
                f"--out {folder}: was made from a different campaign, so its runs cannot be "
                f"continued ({_first_difference(old, campaign.results_part())}); "
                "choose a new folder"
            )
    elif folder.exists() and any(folder.iterdir()):
        raise ConfigError(f"--out {folder}: exists, is not empty and holds no campaign")
    (folder / PARTS).mkdir(parents=True, exist_ok=True)
    for stale in (folder / PARTS).glob(".*.tmp"):  # from a process killed mid-write
        stale.unlink()
    # Rewritten on resume too: same runs, but chunk size and tolerance may have changed.
    _write_atomic(folder / MANIFEST, _manifest_bytes(campaign))
    _write_atomic(folder / SOURCE, campaign.source.encode("utf-8"))
    # No robustarm-output marker: `robustarm run --out DIR` may replace marked folders, and a
    # campaign's results are too costly to lose to a mistyped folder.
    return done_runs(folder)


def _parts(folder: Path) -> Iterator[Path]:
    return iter(sorted((Path(folder) / PARTS).glob("part-*.parquet")))


CORRUPT_SUFFIX = ".corrupt"


def _set_aside(part: Path, error: Exception) -> None:
    """Rename an unreadable part (a disk that filled, a copy cut short) out of the table's
    way, keeping it for inspection, and say so: its runs count as not done and are redone."""
    aside = part.with_name(part.name + CORRUPT_SUFFIX)
    os.replace(part, aside)
    reason = (
        str(error).strip().splitlines()[0][:200] if str(error).strip() else type(error).__name__
    )
    print(
        f"robustarm campaign: {part} is unreadable ({reason}); moved to {aside.name}, its runs "
        "will be run again",
        file=sys.stderr,
    )


def done_runs(folder: Path) -> set[int]:
    """The runs of every readable part on disk (unreadable parts are set aside). A part is
    read whole, every column: one whose run column reads but whose other data pages are
    damaged would otherwise count as done and break every later table."""
    done: set[int] = set()
    for part in list(_parts(folder)):
        try:
            table = pq.read_table(part)
            table.validate(full=True)
            runs = table.column("run").to_pylist()
        except (pa.ArrowException, OSError, KeyError) as exc:
            _set_aside(part, exc)
            continue
        done.update(runs)
    return done


def rows_to_table(rows: Sequence[Row]) -> pa.Table:
    """Rows (dicts) as a table; a key missing from a row is null there."""
    names = list(dict.fromkeys(key for row in rows for key in row))
    return pa.table({name: [row.get(name) for row in rows] for name in names})


def write_part(folder: Path, rows: Sequence[Row]) -> Path:
    """Store a finished chunk's rows as one part, atomically."""
    runs = [int(row["run"]) for row in rows]
    path = Path(folder) / PARTS / f"part-{min(runs):08d}-{max(runs):08d}.parquet"
    _write_table_atomic(path, rows_to_table(rows))
    return path


def _column_order(names: Sequence[str], campaign: Campaign) -> list[str]:
    """Ids, grid values, sampled values, metrics (METRIC_NAMES order, per joint), the rest,
    diverged, message: the same order whatever parts the table was read from."""
    leading = [*ID_COLUMNS, *campaign.axes, *campaign.targets]

    def metric_key(name: str) -> tuple[int, str, int]:
        stem, _, joint = name.rpartition("_")
        if stem in METRIC_NAMES and joint.isdigit():
            return (METRIC_NAMES.index(stem), "", int(joint))
        if name in METRIC_NAMES:
            return (METRIC_NAMES.index(name), "", 0)
        return (len(METRIC_NAMES), name, 0)

    rest = sorted((n for n in names if n not in leading and n not in LAST_COLUMNS), key=metric_key)
    return [n for n in (*leading, *rest, *LAST_COLUMNS) if n in names]


def assemble(folder: Path, campaign: Campaign) -> pa.Table:
    """Every part as one table, one row per run, sorted by run, in canonical column order."""
    tables = [pq.read_table(part) for part in _parts(folder)]
    if not tables:
        return pa.table({"run": pa.array([], pa.int64())})
    table = pa.concat_tables(tables, promote_options="default").sort_by("run")
    runs = table.column("run").to_numpy()
    # Parts never overlap (a resumed campaign skips finished runs), but a table must not
    # count a run twice even if someone copies parts in by hand.
    _, first = np.unique(runs, return_index=True)
    if len(first) != len(runs):
        table = table.take(pa.array(first))
    return table.select(_column_order(table.column_names, campaign))


def write_results(folder: Path, table: pa.Table, *, csv: bool) -> list[Path]:
    """results.parquet, and results.csv when asked."""
    paths = [Path(folder) / TABLE]
    _write_table_atomic(paths[0], table)
    if csv:
        paths.append(Path(folder) / CSV)
        _write_table_atomic(paths[1], table, csv=True)
    return paths


def write_failures(folder: Path, failures: Sequence[dict[str, Any]]) -> Path | None:
    """failures.json listing the failed chunks, or remove a stale one when none failed."""
    path = Path(folder) / FAILURES
    if not failures:
        path.unlink(missing_ok=True)
        return None
    _write_atomic(path, json_text(list(failures)).encode("utf-8"))
    return path


def read_results(folder: Path) -> pa.Table:
    path = Path(folder) / TABLE
    if not path.is_file():
        raise ConfigError(f"{folder}: no {TABLE} (run the campaign first)")
    try:
        regular_file(path, what="the results table", limit=data_limit())
        return pq.read_table(path)
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    except (pa.ArrowException, OSError) as exc:
        raise ConfigError(
            f"{path}: not a readable Parquet table ({str(exc).splitlines()[0][:120]}); "
            "rerun the campaign with --resume to write it again"
        ) from None
