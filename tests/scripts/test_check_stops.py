"""scripts/check.sh (the README's test command, CI's) stops at the first failing step.

Under ``set -e`` bash ignores the failure of a command that is not the last of an ``&&`` or
``||`` list: ``echo "== ruff" && ruff check && ruff format --check`` printed ruff's findings
and went on to a green end. Every step of the check therefore stands on its own line (an
``echo`` may lead one), and the script runs with ``set -euo pipefail``.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = [ROOT / "scripts" / "check.sh", ROOT / ".ci" / "run"]


def _commands(path: Path) -> list[str]:
    lines = [line.split(" #")[0].strip() for line in path.read_text(encoding="utf-8").splitlines()]
    return [line for line in lines if line and not line.startswith("#")]


def test_no_step_hides_in_the_middle_of_an_and_list() -> None:
    for path in SCRIPTS:
        text = path.read_text(encoding="utf-8")
        assert "set -euo pipefail" in text, path
        for line in _commands(path):
            if "||" in line or line.startswith(("if ", "(")):
                continue  # a failure handled on purpose (`|| site=$?`, `if !`, a subshell)
            parts = [p.strip() for p in line.split("&&")]
            for part in parts[:-1]:
                assert part.startswith("echo "), f"{path.name}: {line!r} ignores {part!r} failing"


def test_bash_really_ignores_a_failure_inside_an_and_list(tmp_path: Path) -> None:
    """The reason for the rule above, shown: the script runs on past `false` inside the list."""
    script = tmp_path / "s.sh"
    script.write_text("set -euo pipefail\necho a && false && echo b\necho reached\n")
    done = subprocess.run(["bash", str(script)], capture_output=True, text=True, check=False)
    assert re.search(r"^reached$", done.stdout, re.M) and done.returncode == 0
