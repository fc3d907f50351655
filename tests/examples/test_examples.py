"""Every script in examples/ runs (on a short horizon) and prints its results."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[2] / "examples").glob("*.py"))


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(script: Path, tmp_path) -> None:
    out = subprocess.run(
        [sys.executable, str(script), "0.5", str(tmp_path / "output")],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr
    assert "late max |e|" in out.stdout
    # The numbers it prints are numbers: no run diverged into nan or inf.
    assert not re.search(r"\b(nan|inf)\b", out.stdout, re.IGNORECASE), out.stdout
    assert "diverged" not in out.stdout, out.stdout


def test_there_are_examples() -> None:
    assert {p.name for p in EXAMPLES} >= {"quickstart.py", "from_a_toml_file.py", "real_arm.py"}
