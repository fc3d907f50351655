"""A logged trajectory in: CSV, Parquet or a run folder's series.npz, checked and cleaned.

Columns (CSV header, Parquet column names): ``t, q1..qn, dq1..dqn, tau1..taun``; the ``dq``
columns are optional (all or none). A ``series.npz`` holds arrays ``t`` (T,), ``q``, ``dq``,
``tau`` (T, n), as ``robustarm run`` writes them. Every problem with the data — a missing
column, NaN, time going backwards, columns for another number of joints — is a
:class:`~robustarm.config.ConfigError` naming the file and what is wrong.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robustarm.config import ConfigError
from robustarm.types import Array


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


_COLUMN = re.compile(r"(q|dq|tau)(\d+)")


def _columns_from_table(table: dict[str, Array], n: int, source: str) -> Log:
    """Pick t, q, dq, tau out of named 1-D columns; check names, joint count and values."""
    if "t" not in table:
        raise ConfigError(
            f"{source}: no column 't' (expected t, q1..q{n}, dq1..dq{n}, tau1..tau{n})"
        )
    found: dict[str, set[int]] = {"q": set(), "dq": set(), "tau": set()}
    for name in table:
        match = _COLUMN.fullmatch(name)
        if match:
            found[match.group(1)].add(int(match.group(2)))
    for kind in ("q", "tau"):
        joints = found[kind]
        if joints and max(joints) != n and len(joints) != n:
            raise ConfigError(
                f"{source}: columns {kind}1..{kind}{max(joints)} are for {max(joints)} joints, "
                f"the robot has {n}"
            )
    if found["dq"] and (max(found["dq"]) > n):
        raise ConfigError(f"{source}: column dq{max(found['dq'])}: the robot has {n} joints")
    need = ["q", "tau"] + (["dq"] if found["dq"] else [])
    for kind in need:
        for i in range(1, n + 1):
            if i not in found[kind]:
                raise ConfigError(f"{source}: column {kind}{i} is missing")
    arrays = {"t": np.asarray(table["t"], dtype=float)}
    for kind in need:
        arrays[kind] = np.column_stack(
            [np.asarray(table[f"{kind}{i}"], dtype=float) for i in range(1, n + 1)]
        )
    return _checked(arrays, n, source)


def _checked(arrays: dict[str, Array], n: int, source: str) -> Log:
    t = arrays["t"].reshape(-1)
    for kind, a in arrays.items():
        if a.shape[0] != t.shape[0] or (kind != "t" and a.shape[1:] != (n,)):
            shape = "x".join(map(str, a.shape))
            raise ConfigError(f"{source}: {kind} has shape {shape}, expected ({t.size}, {n})")
        bad = np.argwhere(~np.isfinite(a.reshape(a.shape[0], -1)))
        if bad.size:
            row, col = bad[0]
            label = kind if kind == "t" else f"{kind}{col + 1}"
            raise ConfigError(f"{source}: {label} is not a finite number at row {row + 1}")
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        k = back[0] + 1
        raise ConfigError(
            f"{source}: time goes backwards at row {k + 1} "
            f"(t = {t[k]:.6g} s after {t[k - 1]:.6g} s)"
        )
    if t.size < 2:
        raise ConfigError(f"{source}: {t.size} samples; expected a trajectory")
    return Log(t, arrays["q"], arrays.get("dq"), arrays["tau"], source)


def _read_csv(path: Path) -> dict[str, Array]:
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ConfigError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if r]
    try:
        values = np.array([[float(x) for x in r] for r in body], dtype=float).reshape(len(body), -1)
    except ValueError as exc:
        raise ConfigError(f"{path}: a value is not a number ({exc})") from None
    if values.shape[1] != len(header) and body:
        raise ConfigError(f"{path}: rows have {values.shape[1]} values, the header {len(header)}")
    return {name: values[:, j] for j, name in enumerate(header)}


def _read_parquet(path: Path) -> dict[str, Array]:
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    try:
        table = pq.read_table(path)
    except Exception as exc:  # pyarrow raises its own ArrowInvalid, OSError, ...
        raise ConfigError(f"{path}: not a readable Parquet file ({exc})") from None
    return {name: table.column(name).to_numpy() for name in table.column_names}


def _read_npz(path: Path, n: int) -> Log:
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


def read_log(path: str | Path, n: int) -> Log:
    """Read one log for a robot of ``n`` joints (format by suffix: .csv, .parquet, .npz; a
    folder means its series.npz)."""
    path = Path(path)
    if path.is_dir():
        path = path / "series.npz"
    if not path.is_file():
        raise ConfigError(f"{path}: no such data file")
    suffix = path.suffix.lower()
    if suffix == ".npz":
        return _read_npz(path, n)
    if suffix in (".parquet", ".pq"):
        return _columns_from_table(_read_parquet(path), n, str(path))
    if suffix == ".csv":
        return _columns_from_table(_read_csv(path), n, str(path))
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
