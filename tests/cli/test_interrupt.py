"""Ctrl-C during ``robustarm run``, ``compare`` or ``reproduce``: one line saying what was kept,
exit status 130, no half-written folder — and no traceback from the plot worker that was
importing matplotlib beside the runs."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from robustarm.output.folders import MARKER


@pytest.mark.slow
@pytest.mark.parametrize(
    ("arguments", "said"),
    [
        # 300 s of 50 RK4 substeps a sample (15 M plant steps, compiled): surely still running.
        (
            [
                "run",
                "seed_noisy",
                "--set",
                "simulation.t_final=300",
                "--set",
                "simulation.substeps=50",
            ],
            "nothing was written to",
        ),
        (["compare", "seed_noisy_compare"], "nothing was written to"),  # 13 runs and overlays
        (["reproduce"], "the figures already made are kept in"),
    ],
    ids=["run", "compare", "reproduce"],
)
def test_ctrl_c_says_one_line_and_leaves_no_half_written_folder(
    tmp_path: Path, arguments: list[str], said: str
) -> None:
    out = tmp_path / "out"
    command = [sys.executable, "-m", "robustarm", *arguments, "--out", str(out)]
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
        # well past the imports and the file (~0.5 s idle, ~2 s under CI's load), mid-work
        time.sleep(4)
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C sends: the whole group
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1] == f"robustarm {arguments[0]}: interrupted; {said} {out}"
    assert "Traceback" not in err
    if arguments[0] == "reproduce":  # whole figure folders only, each with its NOTES.md
        for entry in out.iterdir() if out.exists() else ():
            assert entry.name == MARKER or (entry / "NOTES.md").exists(), entry
    else:
        assert not out.exists()


def test_a_ctrl_c_that_lands_in_a_finaliser_is_raised_again_where_it_can_be_handled() -> None:
    """Python ignores a KeyboardInterrupt raised in a weak reference's callback (it prints it
    and runs on); the command's unraisable hook raises it again in the main thread."""
    script = (
        "import sys, time, weakref\n"
        "from robustarm.cli import _deliver_interrupts\n"
        "sys.unraisablehook = _deliver_interrupts\n"
        "class A: pass\n"
        "def callback(ref): raise KeyboardInterrupt\n"
        "a = A(); r = weakref.ref(a, callback)\n"
        "try:\n"
        "    del a\n"
        "    time.sleep(5)\n"
        "    print('ran on')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )

    # SIGINT as a terminal leaves it: a shell's background job (or CI) may start this process
    # with it ignored, and then Python installs no handler for interrupt_main to call.
    def terminal() -> None:
        signal.signal(signal.SIGINT, signal.SIG_DFL)

    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, check=False, preexec_fn=terminal)  # fmt: skip
    assert done.stdout.strip() == "interrupted" and "Exception ignored" not in done.stderr
