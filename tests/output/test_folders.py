"""Output folders keep the user's files, swap atomically, lock, and clean up after crashes."""

from __future__ import annotations

import multiprocessing
import time
from pathlib import Path

import pytest

from robustarm.config import ConfigError
from robustarm.output.folders import (
    MARKER,
    atomic_folder,
    claim_file,
    foreign_files,
    record_file,
    write_marker,
)
from robustarm.output.report import write_report


def _write(target: Path, text: str, *, force: bool = False, kind: str = "run") -> None:
    with atomic_folder(target, kind=kind, force=force) as folder:
        (folder / "metrics.json").write_text(text, encoding="utf-8")
        (folder / "plots").mkdir()
        (folder / "plots" / "error.png").write_bytes(b"png")


def _hidden(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


def test_a_rerun_replaces_robustarms_files_and_keeps_the_users(tmp_path) -> None:
    target = tmp_path / "run"
    _write(target, "first")
    (target / "notes.txt").write_text("mine", encoding="utf-8")
    (target / "mydata").mkdir()
    (target / "mydata" / "important.csv").write_text("1,2", encoding="utf-8")
    assert foreign_files(target) == ["mydata/important.csv", "notes.txt"]
    _write(target, "second")
    assert (target / "metrics.json").read_text(encoding="utf-8") == "second"
    assert (target / "notes.txt").read_text(encoding="utf-8") == "mine"
    assert (target / "mydata" / "important.csv").read_text(encoding="utf-8") == "1,2"
    assert _hidden(tmp_path) == []  # no temporaries, no lock file left beside it


def test_a_users_file_that_would_be_overwritten_is_refused_unless_forced(tmp_path) -> None:
    target = tmp_path / "run"
    _write(target, "first")
    (target / "plots" / "error.png").unlink()
    (target / "plots" / "error.png").write_bytes(b"my own plot")
    write_marker(target, ["metrics.json"], "run")  # robustarm wrote only metrics.json this time
    with pytest.raises(ConfigError, match=r"plots/error.png was not written by robustarm run"):
        _write(target, "second")
    assert (target / "plots" / "error.png").read_bytes() == b"my own plot"
    assert (target / "metrics.json").read_text(encoding="utf-8") == "first"
    assert _hidden(tmp_path) == []
    _write(target, "forced", force=True)  # force never deletes the user's file: kept beside
    assert (target / "plots" / "error.png").read_bytes() == b"png"
    assert (target / "plots" / "error.png.kept").read_bytes() == b"my own plot"


def test_a_foreign_folder_is_refused_and_forced_keeps_its_files(tmp_path) -> None:
    target = tmp_path / "theirs"
    target.mkdir()
    (target / "thesis.tex").write_text("x", encoding="utf-8")
    with pytest.raises(ConfigError, match="was not written by robustarm"):
        _write(target, "x")
    _write(target, "x", force=True)
    assert (target / "thesis.tex").read_text(encoding="utf-8") == "x"
    assert (target / MARKER).exists()


def test_a_second_writer_is_refused_while_the_first_holds_the_folder(tmp_path) -> None:
    target = tmp_path / "run"
    with atomic_folder(target, kind="run") as folder:
        (folder / "a").write_text("1", encoding="utf-8")
        with pytest.raises(ConfigError, match="another robustarm process is writing it"):
            _write(target, "2")
    assert (target / "a").read_text(encoding="utf-8") == "1"
    assert _hidden(tmp_path) == []


def test_temporaries_of_a_killed_writer_are_removed_by_the_next(tmp_path) -> None:
    (tmp_path / ".run.tmp-999999-abc").mkdir()
    (tmp_path / ".run.old-999999-def").mkdir()
    (tmp_path / ".other.tmp-1-x").mkdir()  # another target's: left alone
    _write(tmp_path / "run", "x")
    assert _hidden(tmp_path) == [".other.tmp-1-x"]


def _racer(target: str, i: int, results: multiprocessing.Queue) -> None:  # type: ignore[type-arg]
    try:
        with atomic_folder(Path(target), kind="run") as folder:
            (folder / "who").write_text(str(i), encoding="utf-8")
            time.sleep(0.05)
        results.put("ok")
    except ConfigError as exc:
        results.put("refused" if "another robustarm process" in str(exc) else repr(exc))
    except Exception as exc:  # anything else is the bug this test is about
        results.put(repr(exc))


def test_concurrent_writers_each_succeed_or_get_one_line_and_leave_nothing_hidden(
    tmp_path,
) -> None:
    target = tmp_path / "run"
    context = multiprocessing.get_context("fork")
    results = context.Queue()
    for _round in range(5):
        racers = [context.Process(target=_racer, args=(str(target), i, results)) for i in range(6)]
        for p in racers:
            p.start()
        for p in racers:
            p.join(30)
    outcomes = [results.get(timeout=5) for _ in range(30)]
    assert set(outcomes) <= {"ok", "refused"}, outcomes
    assert "ok" in outcomes
    assert _hidden(tmp_path) == []
    assert (target / "who").exists() and (target / MARKER).exists()


def test_a_report_html_robustarm_did_not_write_is_refused_unless_forced(tmp_path) -> None:
    (tmp_path / "fig.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (tmp_path / "report.html").write_text("<p>my report</p>", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"report\.html: exists and was not written by robustarm"):
        write_report(tmp_path)
    assert (tmp_path / "report.html").read_text(encoding="utf-8") == "<p>my report</p>"
    write_report(tmp_path, force=True)
    write_report(tmp_path)  # now robustarm's page (its generator tag): rewritten freely
    assert 'content="robustarm"' in (tmp_path / "report.html").read_text(encoding="utf-8")


def test_a_file_is_claimed_only_if_robustarm_wrote_it(tmp_path) -> None:
    _write(tmp_path / "run", "x")
    gif = tmp_path / "run" / "animation.gif"
    gif.write_bytes(b"GIF89a mine")
    with pytest.raises(ConfigError, match=r"animation\.gif: exists and was not written"):
        claim_file(gif)
    record_file(gif)  # as animate does after writing it
    claim_file(gif)
    claim_file(tmp_path / "elsewhere.gif")  # absent: fine
    (tmp_path / "elsewhere.gif").write_bytes(b"x")
    with pytest.raises(ConfigError):
        claim_file(tmp_path / "elsewhere.gif")
    claim_file(tmp_path / "elsewhere.gif", force=True)


def test_the_commands_refuse_with_exit_status_2_and_touch_nothing(tmp_path, capsys) -> None:
    from robustarm.cli import main

    (tmp_path / "fig.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (tmp_path / "report.html").write_text("mine", encoding="utf-8")
    assert main(["report", str(tmp_path)]) == 2
    assert "report.html: exists and was not written by robustarm" in capsys.readouterr().err
    assert (tmp_path / "report.html").read_text(encoding="utf-8") == "mine"
    (tmp_path / "clip.gif").write_bytes(b"mine")
    assert main(["animate", str(tmp_path), "--out", str(tmp_path / "clip.gif")]) == 2
    assert "clip.gif: exists and was not written by robustarm" in capsys.readouterr().err
    assert (tmp_path / "clip.gif").read_bytes() == b"mine"


def test_another_kind_of_command_replaces_nothing(tmp_path) -> None:
    """`run --out` a tuning folder deleted study.sqlite, best.toml and tuning.json."""
    target = tmp_path / "tuned"
    _write(target, "tuning", kind="tune")
    with pytest.raises(
        ConfigError, match="holds the output of robustarm tune, which robustarm run"
    ):
        _write(target, "run")
    assert (target / "metrics.json").read_text(encoding="utf-8") == "tuning"
    _write(target, "run", force=True)  # forced: the tuning's files are kept, clashes beside
    assert (target / "metrics.json").read_text(encoding="utf-8") == "run"
    assert (target / "metrics.json.kept").read_text(encoding="utf-8") == "tuning"


@pytest.mark.parametrize("marker", ["{}", "not json", '{"written_by": "robustarm"}'])
def test_a_marker_without_a_list_makes_nothing_robustarms(tmp_path, marker: str) -> None:
    """A rerun deleted notes.txt where the marker listed no files or could not be read."""
    target = tmp_path / "run"
    _write(target, "first")
    (target / "notes.txt").write_text("mine", encoding="utf-8")
    (target / MARKER).write_text(marker, encoding="utf-8")
    assert foreign_files(target, "run") == ["metrics.json", "notes.txt", "plots/error.png"]
    with pytest.raises(ConfigError, match=r"metrics\.json was not written by robustarm"):
        _write(target, "second")
    assert (target / "notes.txt").read_text(encoding="utf-8") == "mine"


def test_empty_folders_of_the_user_are_kept(tmp_path) -> None:
    target = tmp_path / "run"
    _write(target, "first")
    (target / "later" / "deeper").mkdir(parents=True)
    _write(target, "second")
    assert (target / "later" / "deeper").is_dir()
