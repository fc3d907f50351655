"""The folders and files robustarm writes, and the rules that keep a user's own files safe.

* A folder is made under a temporary name beside its target and swapped in only when complete
  (the old one renamed aside, the new one renamed in, then the old one deleted), so a reader
  never sees a half-written folder and a killed run leaves the previous one whole.
* Every folder robustarm writes carries :data:`MARKER`, a JSON file that lists the files it
  wrote. A rerun replaces those and keeps every other file (a user's ``notes.txt`` or
  ``mydata/``, carried into the new folder); a file of the user's that the new output would
  overwrite, or an existing folder without a marker, is refused with one line unless
  ``force`` is given.
* While a folder is written its target is locked (``flock`` on ``.NAME.lock`` beside it), so a
  second writer gets one clear line instead of a race; temporaries a killed writer left behind
  are removed by the next writer that holds the lock (no one else can be using them).
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from robustarm.config import ConfigError

MARKER = ".robustarm-output"
GENERATOR = "robustarm"  # the generator of every HTML page robustarm writes (a <meta> tag)


def _listed(folder: Path) -> set[str] | None:
    """The files the marker of ``folder`` lists, or None where it lists none (a marker written
    before markers listed their files: the whole folder counts as robustarm's)."""
    try:
        data = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = data.get("files") if isinstance(data, dict) else None
    return {str(f) for f in files} if isinstance(files, list) else None


def _files(folder: Path) -> list[str]:
    """Every file under ``folder`` but markers, as sorted relative POSIX paths."""
    return sorted(
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if p.name != MARKER and (p.is_file() or p.is_symlink())
    )


def write_marker(folder: Path, files: list[str]) -> None:
    """Mark ``folder`` as robustarm's, listing ``files`` (relative paths) as written by it."""
    text = json.dumps({"written_by": "robustarm", "files": sorted(set(files))}, indent=1)
    partial = folder / f"{MARKER}.partial"
    partial.write_text(text + "\n", encoding="utf-8")
    os.replace(partial, folder / MARKER)


def foreign_files(folder: Path) -> list[str]:
    """The files under ``folder`` that robustarm did not write (all of them without a marker)."""
    if not folder.is_dir():
        return []
    listed = _listed(folder)
    if listed is None and (folder / MARKER).exists():
        return []
    return [f for f in _files(folder) if listed is None or f not in listed]


def prepare_output_root(out: Path, *, force: bool = False) -> None:
    """Make ``out`` (a folder robustarm fills with several outputs) or refuse a foreign one."""
    check_replaceable(out, force=force)
    out.mkdir(parents=True, exist_ok=True)
    if not (out / MARKER).exists():
        write_marker(out, [])


def check_replaceable(target: Path, *, force: bool = False) -> None:
    """Raise ConfigError unless ``target`` may be (re)written: absent, empty, an earlier
    robustarm output (whose other files will be kept), or any folder with ``force``."""
    target = Path(target)
    resolved = target.resolve()
    if resolved == Path.cwd() or resolved in Path.cwd().parents:
        raise ConfigError(f"--out {target}: is the current folder or one above it; name a new one")
    if not target.exists():
        return
    if not target.is_dir():
        raise ConfigError(f"--out {target}: exists and is not a folder")
    if not force and any(target.iterdir()) and not (target / MARKER).exists():
        raise ConfigError(
            f"--out {target}: exists, is not empty and was not written by robustarm; "
            "choose a new folder (or pass --force to write into it, keeping its files)"
        )


@contextlib.contextmanager
def _locked(target: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``target`` (a ``.NAME.lock`` file beside it) or refuse."""
    path = target.parent / f".{target.name}.lock"
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise ConfigError(
                f"--out {target}: another robustarm process is writing it; wait for it to "
                "finish or choose another folder"
            ) from None
        # The holder before us may have unlinked the file we opened: lock the live one.
        try:
            if os.stat(path).st_ino == os.fstat(fd).st_ino:
                break
        except FileNotFoundError:
            pass
        os.close(fd)
    try:
        yield
    finally:
        path.unlink(missing_ok=True)
        os.close(fd)


def _remove_stale(target: Path) -> None:
    """Delete what killed writers of ``target`` left beside it (called under its lock)."""
    for stale in target.parent.glob(f".{target.name}.*-*"):
        if stale.name.startswith((f".{target.name}.tmp-", f".{target.name}.old-")):
            shutil.rmtree(stale, ignore_errors=True)


def _carry(user: list[str], old: Path, new: Path) -> None:
    """Move the user's files from the old folder into the new one."""
    for rel in user:
        destination = new / rel
        destination.parent.mkdir(parents=True, exist_ok=True)
        os.replace(old / rel, destination)


@contextlib.contextmanager
def atomic_folder(target: Path, *, force: bool = False) -> Iterator[Path]:
    """Yield a fresh temporary folder that replaces ``target`` once the block succeeds.

    The files of ``target`` that robustarm did not write are kept (moved into the new folder);
    one that the new folder also has is refused (ConfigError, nothing changed) unless ``force``.
    """
    check_replaceable(Path(target), force=force)
    target = Path(target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    with _locked(target):
        _remove_stale(target)
        pid = os.getpid()
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-{pid}-", dir=target.parent))
        try:
            yield tmp
            written = _files(tmp)
            user = foreign_files(target)
            clash = sorted(set(user) & set(written))
            if clash and not force:
                raise ConfigError(
                    f"--out {target}: {clash[0]} was not written by robustarm and would be "
                    "overwritten; move it away or pass --force"
                )
            write_marker(tmp, written)
            if target.exists():
                _carry([f for f in user if f not in clash], target, tmp)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        tmp.chmod(0o755)  # mkdtemp makes it private; outputs are meant to be shared
        if not target.exists():
            tmp.rename(target)
            return
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-{pid}-", dir=target.parent))
        old.rmdir()  # the name only: rename needs a free destination
        target.rename(old)
        tmp.rename(target)
        shutil.rmtree(old, ignore_errors=True)


def _is_our_page(path: Path) -> bool:
    try:
        head = path.read_text(encoding="utf-8", errors="replace")[:2000]
    except OSError:
        return False
    return f'<meta name="generator" content="{GENERATOR}">' in head


def claim_file(path: Path, *, force: bool = False) -> None:
    """Raise ConfigError if writing ``path`` would overwrite a file robustarm did not write:
    one its folder's marker does not list (nor, for an HTML page, robustarm's generator tag)."""
    path = Path(path)
    if force or not (path.exists() or path.is_symlink()):
        return
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder; expected a file name")
    listed = _listed(path.parent)
    ours = (path.parent / MARKER).exists() and (listed is None or path.name in listed)
    if not ours and not (path.suffix == ".html" and _is_our_page(path)):
        raise ConfigError(
            f"{path}: exists and was not written by robustarm; choose another name or pass --force"
        )


def record_file(path: Path) -> None:
    """Add ``path`` to its folder's marker, where the folder is robustarm's."""
    folder = Path(path).parent
    listed = _listed(folder)
    if (folder / MARKER).exists() and listed is not None:
        write_marker(folder, [*listed, Path(path).name])


__all__ = [
    "GENERATOR",
    "MARKER",
    "atomic_folder",
    "check_replaceable",
    "claim_file",
    "foreign_files",
    "prepare_output_root",
    "record_file",
    "write_marker",
]
