"""Every script in examples/ runs (on a short horizon) and prints its results."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[1] / "examples").glob("*.py"))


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


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 3
