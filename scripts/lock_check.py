"""The check's environment against its lock (requirements/check.txt), or two locks compared.

    .venv/bin/python scripts/lock_check.py requirements/check.txt
        Every distribution installed in this Python's environment is named by the lock at the
        locked version, and every pin the lock applies to this platform is installed: the
        `pip freeze` of the environment, compared with the lock. Exit 1 with the differences.
    python3 scripts/lock_check.py --changes OLD NEW
        The pins that a refresh (scripts/upgrade.sh) changed, one line each.

Left out of the comparison: robustarm itself (installed from the working tree) and the installers
that make the environment (pip, setuptools, wheel; uv, pinned in requirements/uv.txt).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

INSTALLERS = {"pip", "setuptools", "wheel", "uv", "robustarm"}
_PIN = re.compile(
    r"^([A-Za-z0-9][A-Za-z0-9._-]*)(?:\[[^\]]*\])?==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$"
)


def canonical(name: str) -> str:
    """A distribution's name as the packaging standards compare it (PEP 503)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def pins(lock: Path) -> list[tuple[str, str, str | None]]:
    """(name, version, environment marker or None) of every pin of a `uv pip compile` lock; a
    universal lock pins some names twice, for different Pythons or platforms."""
    out = []
    for line in lock.read_text(encoding="utf-8").splitlines():
        match = _PIN.match(line.strip())
        if match:
            out.append((canonical(match[1]), match[2], match[3]))
    return out


def installed() -> dict[str, str]:
    from importlib.metadata import distributions

    return {canonical(d.metadata["Name"]): d.version for d in distributions()}


def differences(lock: Path) -> list[str]:
    from packaging.markers import Marker

    wanted = {
        name: version
        for name, version, marker in pins(lock)
        if marker is None or Marker(marker).evaluate()
    }
    have = {k: v for k, v in installed().items() if k not in INSTALLERS}
    lines = [f"installed but not in the lock: {n}=={have[n]}" for n in sorted(have.keys() - wanted)]
    lines += [f"locked but not installed: {n}=={wanted[n]}" for n in sorted(wanted.keys() - have)]
    lines += [
        f"{n}: installed {have[n]}, locked {wanted[n]}"
        for n in sorted(have.keys() & wanted.keys())
        if have[n] != wanted[n]
    ]
    return lines


def _versions(lock: Path) -> dict[str, str]:
    """name -> its pinned versions ("2.4.6 | 2.5.5" where Pythons differ)."""
    out: dict[str, list[str]] = {}
    for name, version, _ in pins(lock):
        out.setdefault(name, []).append(version)
    return {name: " | ".join(versions) for name, versions in out.items()}


def changes(old: Path, new: Path) -> list[str]:
    before = _versions(old) if old.stat().st_size else {}
    after = _versions(new)
    lines = [f"+ {n} {after[n]}" for n in sorted(after.keys() - before)]
    lines += [f"- {n} {before[n]}" for n in sorted(before.keys() - after)]
    lines += [
        f"  {n} {before[n]} -> {after[n]}"
        for n in sorted(before.keys() & after.keys())
        if before[n] != after[n]
    ]
    return lines


def main(argv: list[str]) -> int:
    if len(argv) == 3 and argv[0] == "--changes":
        lines = changes(Path(argv[1]), Path(argv[2]))
        print("\n".join(lines) if lines else "the lock is unchanged: every pin is the newest")
        return 0
    if len(argv) == 1 and not argv[0].startswith("-"):
        lines = differences(Path(argv[0]))
        if lines:
            print(f"the environment differs from {argv[0]}:", *lines, sep="\n  ", file=sys.stderr)
            return 1
        print(f"the environment holds exactly what {argv[0]} pins for this platform")
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
