"""Ctrl-C during ``robustarm run``: one line, exit status 130, no folder — and no traceback from
the plot worker that was importing matplotlib beside the run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


@pytest.mark.slow
def test_ctrl_c_during_a_run_says_one_line_and_leaves_no_folder(tmp_path: Path) -> None:
    out = tmp_path / "run"
    # The reference loop (sensors) over 300 s takes minutes: it is surely still running.
    command = [sys.executable, "-m", "robustarm", "run", "seed_noisy",
               "--set", "simulation.t_final=300", "--out", str(out)]  # fmt: skip
    process = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's foreground job
        # Ctrl-C as a terminal delivers it: CI may have started this process with SIGINT ignored.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        time.sleep(6)
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C sends: the whole group
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1] == f"robustarm run: interrupted; nothing was written to {out}"
    assert "Traceback" not in err
    assert not out.exists()
