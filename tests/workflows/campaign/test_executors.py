"""The local executor survives a worker process that dies: its chunk is retried elsewhere."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from robustarm.workflows.campaign import Campaign, LocalExecutor

MARKER = "ROBUSTARM_TEST_DEATHS"


def die_once_on_chunk_3(campaign: Campaign, chunk: tuple[int, ...]) -> list[dict[str, int]]:
    """A task whose worker process exits abruptly the first time it gets chunk (3,)."""
    marker = Path(os.environ[MARKER]) / "died"
    if chunk == (3,) and not marker.exists():
        marker.touch()
        os._exit(1)  # no exception, no cleanup: what a segfault or the OOM killer looks like
    return [{"run": i} for i in chunk]


@pytest.mark.slow
def test_a_dead_worker_loses_nothing(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(MARKER, str(tmp_path))  # inherited by the spawned workers
    campaign = Campaign(name="c", samples=6, chunk_size=1, axes=(), points=())
    done: dict[tuple[int, ...], list[dict[str, int]]] = {}
    failed: list[tuple[int, ...]] = []
    LocalExecutor(2).run(
        die_once_on_chunk_3,
        campaign,
        [(i,) for i in range(6)],
        retries=2,
        on_done=lambda chunk, rows: done.setdefault(chunk, rows),
        on_failed=lambda chunk, attempts, error: failed.append(chunk),
    )
    assert (tmp_path / "died").exists()  # the worker really died
    assert not failed
    assert sorted(done) == [(i,) for i in range(6)]
    assert all(rows == [{"run": chunk[0]}] for chunk, rows in done.items())
