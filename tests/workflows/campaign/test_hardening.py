"""A campaign survives a corrupt part and refuses a bad cluster before it creates anything."""

from __future__ import annotations

import contextlib
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest

from robustarm.config import ConfigError
from robustarm.workflows.campaign import DaskExecutor, LocalExecutor, load_campaign, run_campaign
from robustarm.workflows.campaign.storage import CORRUPT_SUFFIX, PARTS, TABLE

CAMPAIGN = """
base = "seed_ct_uncertain"
name = "tiny"
samples = 3
seed = 5
chunk_size = 1
set = { "simulation.t_final" = 0.05 }

[[distributions]]
type = "relative"
target = "plant.params.m_l1"
percent = 20
"""


def _rows(folder: Path) -> list[dict]:
    """The results table as rows, NaN made comparable (a run that never settles has NaN)."""
    return [
        {k: "nan" if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()}
        for row in pq.read_table(folder / TABLE).to_pylist()
    ]


def test_a_truncated_part_is_set_aside_reported_and_its_runs_redone(tmp_path, capsys) -> None:
    path = tmp_path / "tiny.toml"
    path.write_text(CAMPAIGN, encoding="utf-8")
    campaign = load_campaign(path)
    whole, out = tmp_path / "whole", tmp_path / "out"
    run_campaign(campaign, whole, executor=LocalExecutor(1), progress=False)
    run_campaign(campaign, out, executor=LocalExecutor(1), progress=False)
    part = sorted((out / PARTS).glob("part-*.parquet"))[1]
    data = part.read_bytes()
    part.write_bytes(data[: len(data) // 2])  # a disk that filled mid-write, a copy cut short
    outcome = run_campaign(campaign, out, executor=LocalExecutor(1), resume=True, progress=False)
    assert outcome.complete and not outcome.failures
    assert f"{part} is unreadable" in capsys.readouterr().err
    assert part.with_name(part.name + CORRUPT_SUFFIX).exists()  # kept for inspection
    assert _rows(out) == _rows(whole)


@pytest.mark.parametrize(
    "address", ["not an address", "tcp://host", "http://host:8786", "tcp://host:99999", ""]
)
def test_a_malformed_cluster_address_is_one_line(address) -> None:
    with pytest.raises(ConfigError, match="expected a scheduler address PROTOCOL://HOST:PORT"):
        DaskExecutor(address)


def test_an_unreachable_cluster_is_refused_before_the_campaign_folder_exists(tmp_path) -> None:
    path = tmp_path / "tiny.toml"
    path.write_text(CAMPAIGN, encoding="utf-8")
    out = tmp_path / "out"
    # Port 9 (discard) on loopback: nothing listens, the connection is refused at once.
    cmd = [sys.executable, "-m", "robustarm", "campaign", str(path), "--out", str(out)]
    cmd += ["--cluster", "tcp://127.0.0.1:9"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert "--cluster tcp://127.0.0.1:9: cannot connect" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists()
    bad = [*cmd[:-1], "tcp:/oops"]
    done = subprocess.run(bad, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "expected a scheduler address" in done.stderr
    assert not out.exists()


def test_workers_exit_when_the_campaign_process_is_killed(tmp_path) -> None:
    import os
    import signal
    import time

    import psutil

    path = tmp_path / "long.toml"
    text = CAMPAIGN.replace("samples = 3", "samples = 400").replace("0.05", "2.0")
    path.write_text(text, encoding="utf-8")
    cmd = [sys.executable, "-m", "robustarm", "campaign", str(path), "--out", str(tmp_path / "o")]
    process = subprocess.Popen(
        [*cmd, "--workers", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        parent = psutil.Process(process.pid)
        deadline = time.monotonic() + 120
        children: list[psutil.Process] = []
        # The two workers and multiprocessing's resource tracker.
        while len(children) < 3 and time.monotonic() < deadline:
            time.sleep(0.1)
            children = parent.children(recursive=True)
        assert len(children) >= 3, "the workers did not start"
    finally:
        os.kill(process.pid, signal.SIGKILL)  # the campaign alone: its workers are not told
        process.wait()
    _, alive = psutil.wait_procs(children, timeout=10)
    # An exited process nobody reaps (no init in a container) stays a zombie: it is gone.
    alive = [p for p in alive if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    for p in alive:
        p.kill()
    assert not alive, f"{len(alive)} processes outlived the campaign by 10 s"


def test_chunks_are_made_as_they_are_taken() -> None:
    from itertools import islice

    from robustarm.workflows.campaign.runner import chunks_of

    huge = chunks_of(10**12, {1, 2}, 3)  # a list of it would not fit in any machine
    assert list(islice(huge, 2)) == [(0, 3, 4), (5, 6, 7)]
    assert list(chunks_of(7, {6}, 4)) == [(0, 1, 2, 3), (4, 5)]


def test_a_campaign_too_large_for_memory_is_refused_when_read(tmp_path, monkeypatch) -> None:
    path = tmp_path / "tiny.toml"
    path.write_text(CAMPAIGN.replace("samples = 3", "samples = 1000000000"), encoding="utf-8")
    with pytest.raises(ConfigError, match=r"results table of 1,000,000,000 runs would need about"):
        load_campaign(path)
    monkeypatch.setenv("ROBUSTARM_MEMORY_LIMIT", "1 KiB")
    path.write_text(CAMPAIGN, encoding="utf-8")
    with pytest.raises(ConfigError, match=r"over the limit of 1 KiB \(ROBUSTARM_MEMORY_LIMIT"):
        load_campaign(path)


def test_the_connection_check_answers_a_refused_address_itself() -> None:
    """Nothing listens on a port just closed: the check says so from its own TCP connect,
    without Dask's client (which retries a refused connection until its timeout)."""
    import socket

    listener = socket.create_server(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    listener.close()
    with pytest.raises(ConfigError, match=rf"--cluster tcp://127.0.0.1:{port}: cannot connect"):
        DaskExecutor(f"tcp://127.0.0.1:{port}")._probe()


def _serve(reply: bytes | None) -> tuple[int, Any]:
    """A TCP server on a free port that accepts once and sends ``reply`` (None: nothing)."""
    import socket
    import threading

    listener = socket.create_server(("127.0.0.1", 0))

    def answer() -> None:
        connection, _ = listener.accept()
        with connection, contextlib.suppress(OSError):  # the probe may hang up first
            if reply is not None:
                connection.sendall(reply)
            connection.recv(1)  # hold the line open until the other side closes

    threading.Thread(target=answer, daemon=True).start()
    return listener.getsockname()[1], listener


def test_a_service_that_is_not_a_scheduler_is_refused_before_dask_reads_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """An HTTP server's reply read as a frame length asked for 3.07 EiB; a silent server hung
    forever. The probe reads at most 8 bytes, with a timeout."""
    from robustarm.workflows.campaign import executors

    monkeypatch.setattr(executors, "HANDSHAKE_TIMEOUT", 0.5)
    port, listener = _serve(b"HTTP/1.1 400 Bad Request\r\n\r\n")
    with listener, pytest.raises(ConfigError, match="not as a Dask scheduler does"):
        DaskExecutor(f"tcp://127.0.0.1:{port}")._probe()
    port, listener = _serve(None)
    with listener, pytest.raises(ConfigError, match=r"sent no Dask handshake within 0\.5 s"):
        DaskExecutor(f"tcp://127.0.0.1:{port}")._probe()
    port, listener = _serve((58).to_bytes(8, "little") + b"\x01" + b"\0" * 7)  # as Dask does
    with listener:
        DaskExecutor(f"tcp://127.0.0.1:{port}")._probe()  # no error: left to Dask


def test_a_part_whose_run_column_reads_but_whose_data_does_not_is_set_aside(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Such a part was counted as done (only its run column was read) and broke every later
    table and --resume with the same traceback; parts are now read whole."""
    import numpy as np
    import pyarrow as pa

    from robustarm.workflows.campaign.storage import done_runs

    (tmp_path / PARTS).mkdir()
    part = tmp_path / PARTS / "part-00000000-00009999.parquet"
    table = pa.table({"run": np.arange(10_000), "late_rms_error": np.random.rand(10_000)})
    pq.write_table(table, part, compression="gzip", use_dictionary=False)
    column = pq.ParquetFile(part).metadata.row_group(0).column(1)
    data = bytearray(part.read_bytes())
    middle = column.data_page_offset + column.total_compressed_size // 2
    data[middle : middle + 16] = bytes(b ^ 0xFF for b in data[middle : middle + 16])
    part.write_bytes(bytes(data))
    assert pq.read_table(part, columns=["run"]).num_rows == 10_000  # the run column still reads
    assert done_runs(tmp_path) == set()
    assert (part.parent / (part.name + CORRUPT_SUFFIX)).exists()
    assert "is unreadable" in capsys.readouterr().err
