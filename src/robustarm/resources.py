"""What a piece of work may ask of the machine: memory, and the files it reads.

Memory: the limit is ``ROBUSTARM_MEMORY_LIMIT`` (bytes, or a number with a unit: ``"8 GiB"``,
``"500MB"``) or, by default, half of this machine's physical memory. Work whose estimate
exceeds it is refused with the figure and the way out, instead of a MemoryError halfway (or a
machine that swaps for an hour).

Files: every file robustarm reads from a user is read through :func:`read_bytes`,
:func:`read_text` or checked by :func:`regular_file` first (where a library opens it): a regular
file only — not a folder, a FIFO (which would block), a device (``/dev/zero`` never ends) or a
socket — of at most a stated size, checked before a byte is read. Folders robustarm did not
write are read only :func:`inside` themselves: a link that leads out is not followed. Each
refusal is an :class:`InputError`, one line naming the file and what was expected (exit status
2 from the command line).
"""

from __future__ import annotations

import contextlib
import errno
import math
import os
import re
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

ENVIRONMENT = "ROBUSTARM_MEMORY_LIMIT"
DEFAULT_FRACTION = 0.5
_UNITS = {"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2**10,
          "mib": 2**20, "gib": 2**30, "tib": 2**40}  # fmt: skip


def physical_memory() -> int:
    """This machine's physical memory [bytes]."""
    return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def memory_limit() -> int:
    """The most memory [bytes] one run, batch or campaign table may need (see the module)."""
    text = os.environ.get(ENVIRONMENT, "").strip()
    if not text:
        return int(DEFAULT_FRACTION * physical_memory())
    match = re.fullmatch(r"([0-9]+(?:\.[0-9]*)?(?:[eE][0-9]+)?)\s*([A-Za-z]*)", text)
    size = math.inf
    if match is not None and match.group(2).lower() in _UNITS:
        size = float(match.group(1)) * _UNITS[match.group(2).lower()]
    if not math.isfinite(size) or size > 2**62:  # "1e400 GiB" is no size either
        raise InputError(
            f"{ENVIRONMENT} = {text[:40]!r}: expected a size in bytes, e.g. 8e9 or '8 GiB' "
            "(at most 4 EiB)"
        )
    return int(size)


def size_text(n_bytes: float) -> str:
    """A size in words: '7.3 TiB'."""
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n_bytes >= size:
            return f"{n_bytes / size:.3g} {unit}"
    return f"{n_bytes:.0f} B"


def check_memory(what: str, need: float, way_out: str) -> None:
    """Raise ValueError when ``need`` [bytes] exceeds :func:`memory_limit`, saying both
    figures and ``way_out`` (what to change)."""
    limit = memory_limit()
    if need > limit:
        raise ValueError(
            f"{what} would need about {size_text(need)} of memory, over the limit of "
            f"{size_text(limit)} ({ENVIRONMENT}, default half of this machine's); {way_out}"
        )


class InputError(ValueError):
    """Bad input from a user (a file, a value, a setting): the message names it and says what
    was expected. The command line prints it as one line and exits with status 2; ConfigError
    (an experiment file's key) is one."""


class ConfigError(InputError):
    """An experiment file or override is invalid; the message says where and what was expected.

    Defined here, below every layer that raises it (the C generator refuses a design it cannot
    write with it); :mod:`robustarm.config` re-exports it."""


TEXT_LIMIT = 32 * 2**20
"""The largest text file read whole [bytes]: experiment, campaign, tuning and model files,
URDFs, JSON manifests, Markdown. The largest of these shipped is under 1 MiB."""


def data_limit() -> int:
    """The largest data file (a log: CSV, Parquet, npz) read [bytes]: 1 GiB, or a tenth of
    :func:`memory_limit` where that is less (parsing a CSV takes several times its size)."""
    return min(2**30, memory_limit() // 10)


_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a device"),
          (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket"))  # fmt: skip


def _not_regular(mode: int) -> str:
    return next((kind for test, kind in _KINDS if test(mode)), "not a regular file")


def regular_file(path: str | Path, *, what: str, limit: int = TEXT_LIMIT) -> Path:
    """``path`` if it is a regular file of at most ``limit`` bytes (a link to one counts: the
    user named it); InputError otherwise, naming ``what`` the file was for."""
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise InputError(f"{what} {path}: no such file") from None
    except OSError as exc:
        raise InputError(f"{what} {path}: cannot be read ({exc.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{what} {path}: {_not_regular(info.st_mode)}, expected a file")
    if info.st_size > limit:
        raise InputError(
            f"{what} {path}: {size_text(info.st_size)}, over the {size_text(limit)} such a file "
            "may have"
        )
    return path


@contextlib.contextmanager
def _opened(path: Path, what: str, *, follow: bool) -> Iterator[tuple[BinaryIO, int]]:
    """The regular file ``path`` open for reading, and its size; InputError for anything else.
    O_NONBLOCK: a FIFO (even one put in the file's place after a check) cannot block the open;
    the type is then taken from the open file itself. follow=False: a link is not opened."""
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags if follow else flags | os.O_NOFOLLOW)
    except FileNotFoundError:
        raise InputError(f"{what} {path}: no such file") from None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError(f"{what} {path}: a symbolic link, not followed") from None
        raise InputError(f"{what} {path}: cannot be read ({exc.strerror})") from None
    with os.fdopen(fd, "rb") as f:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"{what} {path}: {_not_regular(info.st_mode)}, expected a file")
        yield f, info.st_size


def read_bytes(path: str | Path, *, what: str, limit: int = TEXT_LIMIT) -> bytes:
    """The content of the regular file ``path`` (see :func:`regular_file`); never more than
    ``limit`` bytes are read, even from a file that grows or is swapped while it is read."""
    path = regular_file(path, what=what, limit=limit)
    with _opened(path, what, follow=True) as (f, _):
        try:
            data = f.read(limit + 1)
        except OSError as exc:
            raise InputError(f"{what} {path}: cannot be read ({exc.strerror})") from None
    if len(data) > limit:
        raise InputError(f"{what} {path}: over the {size_text(limit)} such a file may have")
    return data


def read_head(path: str | Path, limit: int, *, what: str) -> tuple[bytes, int]:
    """The first ``limit`` bytes of the regular file ``path`` and its whole size, for showing
    part of a large file; a symbolic link is not followed (a folder someone sent may hold links
    out of it). InputError for a link, a FIFO, a device, a folder or what cannot be read."""
    with _opened(Path(path), what, follow=False) as (f, size):
        try:
            return f.read(limit), size
        except OSError as exc:
            raise InputError(f"{what} {path}: cannot be read ({exc.strerror})") from None


def read_text(
    path: str | Path, *, what: str, limit: int = TEXT_LIMIT, encoding: str = "utf-8-sig"
) -> str:
    """The text of the regular file ``path``: UTF-8 (a byte-order mark from a Windows editor
    is dropped); InputError naming the first byte that is not."""
    data = read_bytes(path, what=what, limit=limit)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{what} {path}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
            f"{exc.start}); save it as UTF-8"
        ) from None


def npz_sizes(path: str | Path) -> dict[str, int]:
    """Each array's size [bytes] as its .npy header in the .npz ``path`` declares it, read
    before any array is (a 1.5 KB file can declare 8 GB); InputError for what is not an .npz of
    plain arrays."""
    import zipfile

    import numpy as np

    readers = {(1, 0): np.lib.format.read_array_header_1_0,
               (2, 0): np.lib.format.read_array_header_2_0}  # fmt: skip
    sizes = {}
    try:
        with zipfile.ZipFile(path) as archive:
            for info in archive.infolist():
                with archive.open(info) as member:
                    version = np.lib.format.read_magic(member)
                    if version not in readers:
                        raise ValueError(f"{info.filename}: .npy format {version} not read")
                    shape, _, dtype = readers[version](member)
                if dtype.hasobject:
                    raise InputError(f"{path}: {info.filename} holds Python objects, not numbers")
                sizes[info.filename.removesuffix(".npy")] = int(np.prod(shape)) * dtype.itemsize
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        raise InputError(f"{path}: not a readable NumPy .npz archive ({exc})") from None
    return sizes


def check_npz(path: str | Path, *, limit: int) -> None:
    """InputError unless ``path`` is a regular .npz file whose arrays, as their headers
    declare them, need at most ``limit`` bytes once loaded."""
    regular_file(path, what="the .npz file", limit=limit)
    need = sum(npz_sizes(path).values())
    if need > limit:
        raise InputError(
            f"{path}: its arrays declare {size_text(need)}, over the {size_text(limit)} such a "
            "file may hold"
        )


def json_safe(value: object) -> object:
    """``value`` with NumPy numbers and arrays as Python ones and every NaN or infinity as
    None: JSON has neither, and ``json.dumps`` would write ``NaN``, which no JSON reader takes."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, str | bytes):
        return json_safe(value.tolist())  # a NumPy array or scalar
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_text(value: object, *, indent: int | None = 1) -> str:
    """The JSON text of ``value`` (see :func:`json_safe`), valid for any reader: what every
    JSON file robustarm writes holds."""
    import json

    return json.dumps(json_safe(value), indent=indent, allow_nan=False) + "\n"


def inside(folder: str | Path, path: str | Path) -> bool:
    """Whether ``path``, links resolved, lies within ``folder`` (links resolved): what a
    command reading a folder it did not write may open."""
    root = os.path.realpath(folder)
    real = os.path.realpath(path)
    return real == root or real.startswith(root.rstrip(os.sep) + os.sep)


__all__ = [
    "TEXT_LIMIT",
    "InputError",
    "check_memory",
    "check_npz",
    "data_limit",
    "inside",
    "json_safe",
    "json_text",
    "memory_limit",
    "npz_sizes",
    "physical_memory",
    "read_bytes",
    "read_head",
    "read_text",
    "regular_file",
    "size_text",
]
