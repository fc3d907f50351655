"""Build a generated loop once per content hash into the user's cache, and load it.

The compiler is the machine's (``$CC``, then ``cc``, ``gcc``, ``clang`` on PATH), else the one
the ``ziglang`` package ships (``python -m ziglang cc``). A loop's key is the SHA-256 of its
source files (or of the texts its code depends on), the compiler's identity and the flags, so
an edit to a law, a model or the loop builds a new library and an unchanged one is loaded as
built. A build is made in a private folder and renamed into place: two processes building one
loop at once both finish, and the second finds the first's (or keeps its own; either is the
same code). No compiler at all is a :class:`CompilerMissingError`, whose message says what to
install; the engine then runs the reference loop.

The cache is ``$ROBUSTARM_CACHE`` or ``$XDG_CACHE_HOME/robustarm`` (``~/.cache/robustarm``);
each loop is a folder ``loops/<key>/`` with its sources beside the library, for reading.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import hashlib
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

# ISO C99 at -O2 (gcc then contracts no a·b + c into an FMA: the loop rounds as NumPy does),
# position-independent for a shared library; warnings are not errors here (the exported
# library's own check builds with -Werror).
FLAGS = ("-std=c99", "-O2", "-fPIC", "-shared")
LIBRARY = "loop.so"


class CompilerMissingError(RuntimeError):
    """No C compiler on this machine."""


INSTALL = (
    "no C compiler found (cc, gcc or clang on PATH, or $CC): install one (e.g. "
    "`apt install gcc`, `xcode-select --install`) or `pip install ziglang`; until then "
    "simulations run in the reference loop"
)


@functools.cache
def compiler() -> tuple[str, ...]:
    """The compiler's command (a tuple: zig's is several words); CompilerMissingError if none."""
    named = os.environ.get("CC")
    if named and shutil.which(named):
        return (named,)
    for name in ("cc", "gcc", "clang"):
        found = shutil.which(name)
        if found:
            return (found,)
    zig = zig_compiler()
    if zig is not None:
        return zig
    raise CompilerMissingError(INSTALL)


def zig_compiler() -> tuple[str, ...] | None:
    """The C compiler of the ``ziglang`` package, where it is installed."""
    if importlib.util.find_spec("ziglang") is None:
        return None
    return (sys.executable, "-m", "ziglang", "cc")


@functools.cache
def compiler_identity(command: tuple[str, ...]) -> str:
    """The compiler's ``--version`` line: part of a loop's key."""
    done = subprocess.run([*command, "--version"], capture_output=True, text=True, check=False)
    return " ".join(command[-1:]) + ": " + (done.stdout.splitlines() or [""])[0]


def cache_root() -> Path:
    named = os.environ.get("ROBUSTARM_CACHE")
    if named:
        return Path(named)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "robustarm"


def loop_key(files: dict[str, str], command: tuple[str, ...]) -> str:
    digest = hashlib.sha256(compiler_identity(command).encode())
    digest.update(" ".join(FLAGS).encode())
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name].encode() + b"\0")
    return digest.hexdigest()[:32]


def build(files: dict[str, str], main: str, key: dict[str, str] | None = None,
          flags: tuple[str, ...] = ()) -> Path:  # fmt: skip
    """The built library of these source files (name → text; ``main`` the unit compiled),
    from the cache or compiled now. ``key``: the texts that name the build where the files
    differ in what the machine code does not depend on (default: the files); ``flags``: more
    for the compiler and linker (a header folder, a library to link)."""
    command = compiler()
    named = dict(files if key is None else key) | {"flags": " ".join(flags)}
    folder = cache_root() / "loops" / loop_key(named, command)
    library = folder / LIBRARY
    if library.is_file():
        return library
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".build-", dir=folder.parent))
    try:
        for name, text in files.items():
            (work / name).write_text(text, encoding="utf-8")
        out = [*command, *FLAGS, str(work / main), "-o", str(work / LIBRARY), "-lm", *flags]
        done = subprocess.run(out, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            first = next((x for x in done.stderr.splitlines() if "error" in x), done.stderr)
            raise RuntimeError(f"{command[-1]} failed on the generated loop {main}: {first}")
        try:
            os.rename(work, folder)  # atomic; fails where another process got there first
        except OSError:
            if not library.is_file():
                raise
    finally:
        with contextlib.suppress(OSError):
            shutil.rmtree(work)
    return library


@functools.cache
def load(path: Path) -> ctypes.CDLL:
    """The library, loaded once per process."""
    return ctypes.CDLL(str(path))


__all__ = ["INSTALL", "CompilerMissingError", "build", "cache_root", "compiler", "load"]
