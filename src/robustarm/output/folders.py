"""The folders robustarm writes: made under a temporary name, renamed in when complete.

Every folder robustarm writes carries :data:`MARKER`, so a rerun may replace it; any other
existing folder is refused rather than overwritten.
"""

from __future__ import annotations

import contextlib
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from robustarm.config import ConfigError

# Every folder robustarm writes carries this marker, so a rerun may replace it; any other
# existing folder is left alone.
MARKER = ".robustarm-output"


def prepare_output_root(out: Path) -> None:
    """Make ``out`` (a folder robustarm fills with several outputs) or refuse a foreign one."""
    check_replaceable(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text("written by robustarm\n", encoding="utf-8")


def check_replaceable(target: Path) -> None:
    """Raise ConfigError unless ``target`` is absent, empty, or an earlier robustarm output."""
    resolved = Path(target).resolve()
    if resolved == Path.cwd() or resolved in Path.cwd().parents:
        raise ConfigError(f"--out {target}: is the current folder or one above it; name a new one")
    if not target.exists():
        return
    if not target.is_dir():
        raise ConfigError(f"--out {target}: exists and is not a folder")
    if any(target.iterdir()) and not (target / MARKER).exists():
        raise ConfigError(
            f"--out {target}: exists, is not empty and was not written by robustarm; "
            "choose a new folder"
        )


@contextlib.contextmanager
def atomic_folder(target: Path) -> Iterator[Path]:
    """Yield a fresh temporary folder that replaces ``target`` once the block succeeds."""
    check_replaceable(Path(target))
    target = Path(target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        yield tmp
        (tmp / MARKER).write_text("written by robustarm\n", encoding="utf-8")
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    tmp.chmod(0o755)  # mkdtemp makes it private; outputs are meant to be shared
    if target.exists():
        shutil.rmtree(target)
    tmp.rename(target)


__all__ = ["MARKER", "atomic_folder", "check_replaceable", "prepare_output_root"]
