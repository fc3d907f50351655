"""A logged trajectory in: CSV, Parquet or a run folder's series.npz, checked and cleaned.

Columns (CSV header, Parquet column names), by default ``t, q1..qn, dq1..dqn, tau1..taun``; the
``dq`` columns are optional (all or none) and other columns are ignored. A vendor's log with its
own names (``Time`` as a sample index, ``Position1..7``, ``Torque1..7``, ...) is read through a
:class:`LogColumns` mapping: the ``[log]`` table of a small TOML file (``robustarm identify
--columns FILE``; docs/identification.md). A ``series.npz`` holds arrays ``t`` (T,), ``q``,
``dq``, ``tau`` (T, n), as ``robustarm run`` writes them. Every problem with the data — a file
that is not a regular file or is too large, text that is not UTF-8, a missing column, a row of
the wrong length, NaN, time going backwards, columns for another number of joints — is a
:class:`~robustarm.config.ConfigError` naming the file and what is wrong.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Literal, get_args

import numpy as np

from robustarm.config import ConfigError
from robustarm.resources import InputError, check_npz, data_limit, read_text, regular_file
from robustarm.types import Array

TimeUnit = Literal["s", "ms", "us", "ns", "sample"]
MAX_MAGNITUDE = 1e12  # no logged value of an arm is larger (in SI units); 1e150 overflows W^T W
_SECONDS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


@dataclass(frozen=True)
class LogColumns:
    """How a log names its columns and gives its time (the ``[log]`` table of ``--columns``).

    t : the time column; time_unit : "s", "ms", "us", "ns", or "sample" (the column is a sample
    index, t = index / rate); rate : the sample rate [Hz] for "sample"; q, dq, tau : the column
    names of joint i's position [rad or m], velocity and torque [N·m or N], with ``{i}`` for
    the joint's number (dq optional in the log: all its columns or none); first_joint : the
    number the log gives the first joint, 1 (``Position1``…) or 0 (``actual_q_0``…, as UR's
    RTDE and libfranka name them).
    """

    t: str = "t"
    time_unit: TimeUnit = "s"
    rate: float = 0.0
    q: str = "q{i}"
    dq: str = "dq{i}"
    tau: str = "tau{i}"
    first_joint: int = 1

    def __post_init__(self) -> None:
        if self.first_joint not in (0, 1):
            raise ConfigError(f"log.first_joint = {self.first_joint!r}: expected 1 (the first "
                              "joint's columns end in 1) or 0")  # fmt: skip
        if self.time_unit not in get_args(TimeUnit):
            raise ConfigError(
                f"log.time_unit = {self.time_unit!r}: expected one of {get_args(TimeUnit)}"
            )
        if self.time_unit == "sample" and not (math.isfinite(self.rate) and self.rate > 0):
            raise ConfigError(
                f"log.rate = {self.rate!r}: expected the sample rate [Hz] > 0 for "
                "time_unit = 'sample'"
            )
        for kind in ("q", "dq", "tau"):
            name = getattr(self, kind)
            if not isinstance(name, str) or "{i}" not in name:
                raise ConfigError(
                    f"log.{kind} = {name!r}: expected a column name with {{i}} for the joint "
                    f"number, e.g. 'Position{{i}}'"
                )

    def name(self, kind: str, i: int) -> str:
        """The column of ``kind`` ("q", "dq", "tau") for joint i (1-based, whatever the log's
        first_joint)."""
        return str(getattr(self, kind)).replace("{i}", str(i - 1 + self.first_joint))

    def joints(self, kind: str, table: dict[str, Array]) -> set[int]:
        """The joint numbers i for which ``table`` has ``kind``'s column."""
        head, _, tail = str(getattr(self, kind)).partition("{i}")
        pattern = re.compile(re.escape(head) + r"(\d+)" + re.escape(tail))
        shift = 1 - self.first_joint
        return {int(m.group(1)) + shift for name in table if (m := pattern.fullmatch(name))}

    def seconds(self, stamps: Array) -> Array:
        """The time column in seconds."""
        if self.time_unit == "sample":
            return stamps / self.rate
        return stamps * _SECONDS[self.time_unit]

    def describe(self, n: int) -> str:
        return (
            f"{self.t}, {self.name('q', 1)}..{self.name('q', n)}, "
            f"[{self.name('dq', 1)}..{self.name('dq', n)}], "
            f"{self.name('tau', 1)}..{self.name('tau', n)}"
        )


def read_columns(path: str | Path) -> LogColumns:
    """The :class:`LogColumns` of the ``[log]`` table of a TOML file; ConfigError naming the key."""
    from robustarm.config.files import read_toml

    _, table = read_toml(path, "column mapping")
    log = table.get("log")
    if not isinstance(log, dict):
        raise ConfigError(f"{path}: expected a [log] table (t, time_unit, rate, q, dq, tau)")
    known = {f.name for f in fields(LogColumns)}
    unknown = sorted(set(log) - known)
    if unknown:
        raise ConfigError(
            f"{path}: log.{unknown[0]} is not a key of [log] (expected {', '.join(sorted(known))})"
        )
    for key, value in log.items():
        wanted = float if key == "rate" else int if key == "first_joint" else str
        if key == "rate" and isinstance(value, int) and not isinstance(value, bool):
            log[key] = value = float(value)
        if not isinstance(value, wanted) or isinstance(value, bool):
            raise ConfigError(f"{path}: log.{key} = {value!r}: expected a {wanted.__name__}")
    return LogColumns(**log)


@dataclass(frozen=True)
class Log:
    """One raw log: t (T,) [s]; q (T, n); dq (T, n) or None; tau (T, n); source: the file."""

    t: Array
    q: Array
    dq: Array | None
    tau: Array
    source: str

    @property
    def n(self) -> int:
        return int(self.q.shape[1])


def _columns_from_table(
    table: dict[str, Array], n: int, source: str, columns: LogColumns = LogColumns()
) -> Log:
    """Pick t, q, dq, tau out of named 1-D columns; check names, joint count and values."""
    expected = f"expected {columns.describe(n)}"
    if columns.t not in table:
        raise ConfigError(f"{source}: no column {columns.t!r} ({expected})")
    found = {kind: columns.joints(kind, table) for kind in ("q", "dq", "tau")}
    for kind in ("q", "tau"):
        joints = found[kind]
        if joints and max(joints) != n and len(joints) != n:
            raise ConfigError(
                f"{source}: columns {columns.name(kind, 1)}..{columns.name(kind, max(joints))} "
                f"are for {max(joints)} joints, the robot has {n}"
            )
    if found["dq"] and max(found["dq"]) > n:
        raise ConfigError(
            f"{source}: column {columns.name('dq', max(found['dq']))}: the robot has {n} joints"
        )
    need = ["q", "tau"] + (["dq"] if found["dq"] else [])
    for kind in need:
        for i in range(1, n + 1):
            if i not in found[kind]:
                raise ConfigError(
                    f"{source}: column {columns.name(kind, i)} is missing ({expected})"
                )
    arrays = {"t": columns.seconds(_numbers(table[columns.t], columns.t, source))}
    for kind in need:
        arrays[kind] = np.column_stack(
            [_numbers(table[columns.name(kind, i)], columns.name(kind, i), source)
             for i in range(1, n + 1)]
        )  # fmt: skip
    names = {kind: [columns.name(kind, i) for i in range(1, n + 1)] for kind in need}
    return _checked(arrays, n, source, {"t": [columns.t], **names})


def _numbers(column: Array, name: str, source: str) -> Array:
    """A column the log's mapping names, as numbers (the others are never converted: a log's
    status or frame-name columns do not stop it from being read)."""
    try:
        return np.asarray(column, dtype=float)
    except (TypeError, ValueError):
        for k, cell in enumerate(np.asarray(column).reshape(-1)):
            try:
                float(cell)
            except (TypeError, ValueError):
                raise ConfigError(f"{source}: {str(cell).strip()[:30]!r} in column {name!r} "
                                  f"(sample {k + 1}) is not a number") from None  # fmt: skip
        raise ConfigError(f"{source}: column {name} holds values that are not numbers") from None


def _checked(arrays: dict[str, Array], n: int, source: str,
             names: dict[str, list[str]] | None = None) -> Log:  # fmt: skip
    """``names``: the log's own column names per kind, for the messages."""
    t = arrays["t"].reshape(-1)
    for kind, a in arrays.items():
        if a.shape[0] != t.shape[0] or (kind != "t" and a.shape[1:] != (n,)):
            shape = "x".join(map(str, a.shape))
            raise ConfigError(f"{source}: {kind} has shape {shape}, expected ({t.size}, {n})")
        bad = np.argwhere(~np.isfinite(a.reshape(a.shape[0], -1)))
        if bad.size:
            row, col = bad[0]
            label = kind if kind == "t" else f"{kind}{col + 1}"
            if names and kind in names and names[kind][col] != label:
                label = f"{label} (column {names[kind][col]!r})"
            raise ConfigError(f"{source}: {label} is not a finite number at row {row + 1}")
    big = np.argwhere(np.abs(np.column_stack([a.reshape(t.size, -1) for a in arrays.values()]))
                      > MAX_MAGNITUDE)  # fmt: skip
    if big.size:
        row = big[0][0]
        raise ConfigError(
            f"{source}: a value beyond {MAX_MAGNITUDE:.0e} at row {row + 1}: no arm's position, "
            "velocity, torque or time is that large (expected SI units)"
        )
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        k = back[0] + 1
        raise ConfigError(
            f"{source}: time goes backwards at row {k + 1} "
            f"(t = {t[k]:.6g} s after {t[k - 1]:.6g} s)"
        )
    if t.size < 2:
        raise ConfigError(f"{source}: {t.size} samples; expected a trajectory")
    if t[-1] <= t[0]:
        raise ConfigError(f"{source}: every time stamp is {t[0]:g} s: expected time that advances")
    return Log(t, arrays["q"], arrays.get("dq"), arrays["tau"], source)


def _read_csv(path: Path) -> dict[str, Array]:
    text = read_text(path, what="data file", limit=data_limit())  # BOM dropped; UTF-8 checked
    rows = csv.reader(io.StringIO(text, newline=""))
    header = [h.strip() for h in next(rows, [])]
    if not any(header):
        raise ConfigError(f"{path}: empty (expected a header line, then one sample per line)")
    body = []
    for number, row in enumerate(rows, start=2):
        if not row or not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise ConfigError(
                f"{path}: line {number} has {len(row)} values, the header {len(header)}"
            )
        body.append(row)
    if not body:
        raise ConfigError(f"{path}: a header and no samples (expected one sample per line)")
    try:
        values = np.array(body, dtype=float)
    except ValueError:  # some column is text: kept as text, converted only if the log uses it
        cells = np.array(body, dtype=object)
        return {name: cells[:, j] for j, name in enumerate(header)}
    return {name: values[:, j] for j, name in enumerate(header)}


def _read_parquet(path: Path) -> dict[str, Array]:
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    regular_file(path, what="data file", limit=data_limit())
    try:
        table = pq.read_table(path)
    except Exception as exc:  # pyarrow raises its own ArrowInvalid, OSError, ...
        raise ConfigError(f"{path}: not a readable Parquet file ({exc})") from None
    return {name: table.column(name).to_numpy() for name in table.column_names}


def _read_npz(path: Path, n: int) -> Log:
    try:
        check_npz(path, limit=data_limit())
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: np.asarray(data[k], dtype=float) for k in ("t", "q", "tau") if k in data}
            if "dq" in data:
                arrays["dq"] = np.asarray(data["dq"], dtype=float)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{path}: not a readable .npz file ({exc})") from None
    for key in ("t", "q", "tau"):
        if key not in arrays:
            raise ConfigError(f"{path}: no array {key!r} (expected t, q, dq, tau)")
    width = arrays["q"].shape[-1] if arrays["q"].ndim == 2 else 0
    if width != n:
        raise ConfigError(f"{path}: q has {width} joints' columns, the robot has {n}")
    return _checked(arrays, n, str(path))


def read_log(path: str | Path, n: int, columns: LogColumns | None = None) -> Log:
    """Read one log for a robot of ``n`` joints (format by suffix: .csv, .parquet, .npz; a
    folder means its series.npz); ``columns``: how a CSV or Parquet log names its columns."""
    path = Path(path)
    if path.is_dir():
        path = path / "series.npz"
    columns = columns or LogColumns()
    try:
        regular_file(path, what="data file", limit=data_limit())
        suffix = path.suffix.lower()
        if suffix == ".npz":
            return _read_npz(path, n)
        if suffix in (".parquet", ".pq"):
            return _columns_from_table(_read_parquet(path), n, str(path), columns)
        if suffix == ".csv":
            return _columns_from_table(_read_csv(path), n, str(path), columns)
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    raise ConfigError(f"{path}: unknown data format {suffix!r} (expected .csv, .parquet or .npz)")


def write_csv(path: str | Path, t: Array, q: Array, tau: Array, dq: Array | None = None) -> None:
    """Write a log in the CSV layout :func:`read_log` reads (full precision)."""
    n = q.shape[1]
    header = ["t"] + [f"q{i + 1}" for i in range(n)]
    columns = [t[:, None], q]
    if dq is not None:
        header += [f"dq{i + 1}" for i in range(n)]
        columns.append(dq)
    header += [f"tau{i + 1}" for i in range(n)]
    columns.append(tau)
    np.savetxt(path, np.hstack(columns), delimiter=",", header=",".join(header), comments="",
               fmt="%.17g")  # fmt: skip
