"""What a newcomer hit on the command line (issue: a newcomer's first hour): a closed pipe, the
printed metrics' units."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

RUN = ["run", "seed_scara_k1000", "--set", "simulation.t_final=0.2"]


@pytest.mark.slow
def test_a_closed_pipe_ends_the_command_quietly(tmp_path: Path) -> None:
    """`robustarm run … | head -0`: no BrokenPipeError traceback; the folder is written whole."""
    out = tmp_path / "run"
    process = subprocess.Popen(
        [sys.executable, "-m", "robustarm", *RUN, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert process.stdout is not None
    process.stdout.close()  # the reader is gone before the first line
    _, err = process.communicate(timeout=300)
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert process.returncode == 141  # as SIGPIPE ends other tools
    assert (out / "metrics.json").is_file()


@pytest.mark.slow
def test_the_printed_metrics_carry_their_units(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "robustarm", *RUN, "--out", str(tmp_path / "run")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    # the SCARA's third joint is prismatic: metres and newtons there
    assert any(line.split()[:2] == ["late_max_error", "[rad,"] and "m," in line for line in lines)
    assert any(line.startswith("  max_torque [N·m, N·m, N, N·m]") for line in lines)
    assert any(line.startswith("  rho_final [rad/s²]") for line in lines)
