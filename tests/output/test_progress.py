"""Progress where stderr is not a terminal (a log, CI, a pipe): plain lines, not nothing."""

from __future__ import annotations

import io

import pytest

from robustarm.output import progress


def test_a_log_gets_plain_progress_lines(monkeypatch: pytest.MonkeyPatch) -> None:
    log = io.StringIO()  # not a terminal
    monkeypatch.setattr(progress.sys, "stderr", log)
    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    with progress.bar(total=4, desc="campaign", unit="run") as runs:
        for _ in range(4):
            runs.update()
    lines = log.getvalue().splitlines()
    assert lines and all("\r" not in line for line in lines)
    assert lines[-1].startswith("campaign: 100%") and "4/4" in lines[-1]


def test_short_work_prints_nothing_to_a_log(monkeypatch: pytest.MonkeyPatch) -> None:
    log = io.StringIO()
    monkeypatch.setattr(progress.sys, "stderr", log)
    with progress.bar(total=4, desc="run", unit="sample") as samples:
        samples.update(4)
    assert log.getvalue() == ""  # under LOG_INTERVAL: no line at all


def test_disabled_prints_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    log = io.StringIO()
    monkeypatch.setattr(progress.sys, "stderr", log)
    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    with progress.bar(total=2, desc="x", unit="run", enabled=False) as runs:
        runs.update(2)
    assert log.getvalue() == ""


def test_a_run_reported_at_once_gets_no_bar_and_a_long_one_does(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The compiled engine reports a run's progress once it has ended: no bar is made for it.
    Work that takes longer than progress.SHORT gets its bar at the first report after that."""
    log = io.StringIO()
    monkeypatch.setattr(progress.sys, "stderr", log)
    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    made: list[object] = []
    real = progress.bar
    monkeypatch.setattr(progress, "bar", lambda **kw: made.append(kw) or real(**kw))
    with progress.progress_bar("quick") as report:
        for done in range(1000, 10_001, 1000):
            report(done, 10_000)
    assert not made and log.getvalue() == ""
    monkeypatch.setattr(progress, "SHORT", 0.0)
    with progress.progress_bar("slow") as report:
        for done in range(1000, 10_001, 1000):
            report(done, 10_000)
    assert len(made) == 1
    assert log.getvalue().splitlines()[-1].startswith("slow: 100%")
