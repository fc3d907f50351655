"""scripts/lock_check.py: the check's environment compared with its lock, both ways."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("lock_check", ROOT / "scripts" / "lock_check.py")
assert _spec is not None and _spec.loader is not None
lock_check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lock_check)

LOCK = ROOT / "requirements" / "check.txt"


def test_a_universal_lock_keeps_every_fork_of_a_name() -> None:
    numpy = [(v, m) for name, v, m in lock_check.pins(LOCK) if name == "numpy"]
    assert len(numpy) >= 1 and all(v for v, _ in numpy)
    assert any(m is None or "3.12" in m for _, m in numpy)


def test_this_environment_is_the_lock() -> None:
    """The suite runs in what scripts/check.sh installed: exactly the lock."""
    assert lock_check.differences(LOCK) == []


def test_a_wrong_pin_and_a_missing_one_are_reported(tmp_path: Path) -> None:
    have = lock_check.installed()
    name = "numpy"
    lock = tmp_path / "check.txt"
    lock.write_text(
        f"{name}==0.0.1 \\\n    --hash=sha256:00\nno-such-package==1.0 ; python_version >= '3'\n",
        encoding="utf-8",
    )
    lines = lock_check.differences(lock)
    assert f"{name}: installed {have[name]}, locked 0.0.1" in lines
    assert "locked but not installed: no-such-package==1.0" in lines
    assert any(line.startswith("installed but not in the lock: ") for line in lines)


def test_changes_between_two_locks(tmp_path: Path) -> None:
    old, new = tmp_path / "old.txt", tmp_path / "new.txt"
    old.write_text("a==1.0\nb==2.0\n", encoding="utf-8")
    new.write_text("a==1.1\nc==3.0\n", encoding="utf-8")
    assert lock_check.changes(old, new) == ["+ c 3.0", "- b 2.0", "  a 1.0 -> 1.1"]
