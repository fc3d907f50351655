"""The folders and files robustarm writes, and the rules that keep a user's own files safe.

* A folder is made under a temporary name beside its target and swapped in only when complete
  (the old one renamed aside, the new one renamed in, then the old one deleted), so a reader
  never sees a half-written folder and a killed run leaves the previous one whole.
* Every folder robustarm writes carries :data:`MARKER`, a JSON file that names the command
  that wrote it (``run``, ``tune``, …) and lists the files it wrote. A rerun of the same kind of
  command replaces those and keeps every other file (a user's ``notes.txt`` or ``mydata/``,
  empty folders too, carried into the new folder). Anything else is a clash, refused with one
  line unless ``force`` is given: an existing folder without a marker, one another kind of
  command wrote (``run --out`` a tuning folder), a file of the user's the new output would
  overwrite. A marker that cannot be read, or lists no files, makes nothing robustarm's.
* ``force`` never deletes what the marker does not list: the files of a folder without a
  marker, or of another command's output, are kept; a file of the user's that the new output
  writes too is kept beside it as ``NAME.kept``.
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
from robustarm.resources import InputError, read_text

MARKER = ".robustarm-output"
GENERATOR = "robustarm"  # the generator of every HTML page robustarm writes (a <meta> tag)


def _owner(folder: Path) -> tuple[str | None, set[str] | None]:
    """What the marker of ``folder`` says: the command that wrote it (None for markers older
    than kinds) and the files it lists (None where it cannot be read or lists none: then
    nothing there is robustarm's)."""
    try:
        data = json.loads(read_text(folder / MARKER, what="robustarm's marker", limit=2**24))
    except (InputError, ValueError):
        return None, None
    if not isinstance(data, dict):
        return None, None
    kind, files = data.get("command"), data.get("files")
    listed = {str(f) for f in files} if isinstance(files, list) else None
    return (kind if isinstance(kind, str) else None), listed


def _files(folder: Path) -> list[str]:
    """Every file under ``folder`` but markers, as sorted relative POSIX paths."""
    return sorted(
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if p.name != MARKER and (p.is_file() or p.is_symlink())
    )


def _empty_folders(folder: Path) -> list[str]:
    return sorted(
        p.relative_to(folder).as_posix()
        for p in folder.rglob("*")
        if p.is_dir() and not p.is_symlink() and not any(p.iterdir())
    )


def write_marker(folder: Path, files: list[str], kind: str) -> None:
    """Mark ``folder`` as written by the robustarm command ``kind``, listing ``files``
    (relative paths) as its own."""
    text = json.dumps(
        {"written_by": "robustarm", "command": kind, "files": sorted(set(files))}, indent=1
    )
    partial = folder / f"{MARKER}.partial"
    partial.write_text(text + "\n", encoding="utf-8")
    os.replace(partial, folder / MARKER)


def foreign_files(folder: Path, kind: str | None = None) -> list[str]:
    """The files under ``folder`` that robustarm's ``kind`` of command did not write: all of
    them without a readable marker, or where another kind wrote the folder."""
    if not folder.is_dir():
        return []
    theirs, listed = _owner(folder)
    if listed is None or (kind is not None and theirs not in (None, kind)):
        listed = set()
    return [f for f in _files(folder) if f not in listed]


def prepare_output_root(out: Path, *, kind: str, force: bool = False) -> None:
    """Make ``out`` (a folder robustarm fills with several outputs) or refuse a foreign one."""
    check_replaceable(out, kind=kind, force=force)
    out.mkdir(parents=True, exist_ok=True)
    if not (out / MARKER).exists():
        write_marker(out, [], kind)


def check_replaceable(target: Path, *, kind: str, force: bool = False) -> None:
    """Raise ConfigError unless ``target`` may be (re)written by the command ``kind``: absent,
    empty, an earlier output of the same kind (whose other files will be kept), or any folder
    with ``force`` (whose files will all be kept)."""
    target = Path(target)
    resolved = target.resolve()
    if resolved == Path.cwd() or resolved in Path.cwd().parents:
        raise ConfigError(f"--out {target}: is the current folder or one above it; name a new one")
    above = next((p for p in target.parents if p.exists()), None)
    if above is not None and not above.is_dir():
        raise ConfigError(f"--out {target}: {above} is a file, not a folder to write into")
    if not target.exists():
        return
    if not target.is_dir():
        raise ConfigError(f"--out {target}: exists and is not a folder")
    if force or not any(target.iterdir()):
        return
    if not (target / MARKER).exists():
        raise ConfigError(
            f"--out {target}: exists, is not empty and was not written by robustarm; "
            "choose a new folder (or pass --force to write into it, keeping its files)"
        )
    theirs, _ = _owner(target)
    if theirs is not None and theirs != kind:
        raise ConfigError(
            f"--out {target}: holds the output of robustarm {theirs}, which robustarm {kind} "
            "does not replace; choose a new folder (or pass --force to write into it, keeping "
            "every file there)"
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


def _carry(user: list[str], clash: list[str], empty: list[str], old: Path, new: Path) -> None:
    """Move the user's files (and empty folders) from the old folder into the new one; a file
    the new folder has too (a clash passed with force) is kept beside it as NAME.kept."""
    for rel in user:
        destination = new / (f"{rel}.kept" if rel in clash else rel)
        destination.parent.mkdir(parents=True, exist_ok=True)
        os.replace(old / rel, destination)
    for rel in empty:
        (new / rel).mkdir(parents=True, exist_ok=True)


@contextlib.contextmanager
def atomic_folder(target: Path, *, kind: str, force: bool = False) -> Iterator[Path]:
    """Yield a fresh temporary folder that replaces ``target`` once the block succeeds; the
    command ``kind`` ("run", "tune", …) is written in its marker.

    The files of ``target`` that this kind of command did not write are kept (moved into the
    new folder); one that the new folder also has is refused (ConfigError, nothing changed), or
    with ``force`` kept as NAME.kept.
    """
    check_replaceable(Path(target), kind=kind, force=force)
    target = Path(target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    with _locked(target):
        _remove_stale(target)
        pid = os.getpid()
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-{pid}-", dir=target.parent))
        try:
            yield tmp
            written = _files(tmp)
            user = foreign_files(target, kind)
            clash = sorted(set(user) & set(written))
            if clash and not force:
                raise ConfigError(
                    f"--out {target}: {clash[0]} was not written by robustarm {kind} and would "
                    "be overwritten; move it away (or pass --force to keep it as "
                    f"{clash[0]}.kept)"
                )
            empty = _empty_folders(target) if target.is_dir() else []
            write_marker(tmp, written, kind)
            if target.exists():
                _carry(user, clash, [e for e in empty if not (tmp / e).exists()], target, tmp)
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


def _starts_with(path: Path, signature: str) -> bool:
    try:
        with path.open("rb") as f:
            return f.read(len(signature.encode())).decode("utf-8", "replace") == signature
    except OSError:
        return False


def _is_our_page(path: Path) -> bool:
    try:
        head = path.read_text(encoding="utf-8", errors="replace")[:2000]
    except OSError:
        return False
    return f'<meta name="generator" content="{GENERATOR}">' in head


def claim_file(path: Path, *, force: bool = False, signature: str = "") -> None:
    """Raise ConfigError if writing ``path`` would overwrite a file robustarm did not write:
    one its folder's marker does not list (nor, for an HTML page, robustarm's generator tag;
    nor a text file whose first line starts with ``signature``, the line robustarm writes)."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder; expected a file name")
    if force or not (path.exists() or path.is_symlink()):
        return
    ours = path.name in (_owner(path.parent)[1] or set()) or (
        bool(signature) and _starts_with(path, signature)
    )
    if not ours and not (path.suffix == ".html" and _is_our_page(path)):
        raise ConfigError(
            f"{path}: exists and was not written by robustarm; choose another name or pass --force"
        )


def record_file(path: Path) -> None:
    """Add ``path`` to its folder's marker, where the folder is robustarm's."""
    folder = Path(path).parent
    kind, listed = _owner(folder)
    if listed is not None:
        write_marker(folder, [*listed, Path(path).name], kind or "robustarm")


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
