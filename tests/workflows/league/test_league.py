"""robustarm league: every entry tuned on the same plants with the same budget and scored on the
same hold-out plants; the leaderboard's files; a re-run from the file gives the same
leaderboard; a league stopped inside an entry resumes to the leaderboard of an uninterrupted
run; bad league files are one line, exit 2, no folder. A small league (two-link, 1 s runs)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from robustarm.cli import main
from robustarm.workflows.league import command
from robustarm.workflows.league.shipped import shipped_leagues

SMALL = """
name = "small"
notes = "Two laws and a fixed design on the ±30 % arm, 1 s runs with noisy encoders."
uncertainty = "seed_uncertain_30pct"
samples = 3
holdout = 6
seed = 7
trials = 4

[set]
"simulation.t_final" = 1.0
"sensors.noise_q" = [1e-4, 1e-4]
"simulation.delay_samples" = 1

[[objectives]]
metric = "late_max_error"
statistic = "p95"

[[constraints]]
metric = "diverged"
max = 0
at = "every"

[[entries]]
name = "computed torque"
base = "seed_ct_uncertain"
[[entries.parameters]]
type = "natural"
omega_n = [2.0, 40.0]
zeta = [0.4, 3.0]

[[entries]]
name = "ADRC"
base = "seed_ct_uncertain"
replace = { controller = { type = "adrc", omega_c = [8.0, 8.0], omega_o = [40.0, 40.0] } }
[[entries.parameters]]
type = "float"
target = "controller.omega_c"
per_joint = true
low = 2.0
high = 30.0
log = true

[[entries]]
name = "seed design"
base = "seed_adaptive_k1000_eps007"
set = { "controller.vdot_source" = "difference" }
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("league")
    (folder / "small.toml").write_text(SMALL, encoding="utf-8")
    out = folder / "out"
    assert main(["league", str(folder / "small.toml"), "--out", str(out), "--quiet"]) == 0
    return folder, out


def _board(out: Path) -> dict:
    return json.loads((out / "league.json").read_text(encoding="utf-8"))


def _comparable(board: dict) -> list:
    return [(e["rank"], e["name"], e["params"], e["holdout"]["value"], e["per_plant"])
            for e in board["entries"]]  # fmt: skip


def test_every_entry_is_tuned_and_scored_on_the_same_plants(small) -> None:
    _, out = small
    board = _board(out)
    assert [e["name"] for e in board["entries"]] != []
    assert {e["name"] for e in board["entries"]} == {"computed torque", "ADRC", "seed design"}
    for e in board["entries"]:
        assert e["holdout"]["size"] == 6
        assert len(e["per_plant"]["objective"]) == 6
        assert (out / e["folder"] / "design.toml").is_file()
        assert e["c"].startswith("c/"), e["c"]  # every entry here is deployable: its C exists
        header, source = e["c"].split(", ")
        assert (out / e["folder"] / header).is_file() and (out / e["folder"] / source).is_file()
        if e["tuned"]:
            assert e["trials"]["in_study"] == 4
            assert (out / e["folder"] / "tune" / "tuning.json").is_file()
        else:
            assert e["trials"] is None and e["params"] is None
    # the order: feasible first, then by the hold-out objective
    keys = [(not e["holdout"]["feasible"], e["holdout"]["value"][0]) for e in board["entries"]]
    assert keys == sorted(keys)
    assert board["winner"] == board["entries"][0]["name"]
    for name in ("leaderboard.md", "leaderboard.html", "distributions.png", "pareto.png"):
        assert (out / name).stat().st_size > 0
    table = pq.read_table(out / "holdout.parquet").to_pydict()
    assert len(table["entry"]) == 3 * 6
    first = board["entries"][0]
    mine = [
        v for e, v in zip(table["entry"], table["objective"], strict=True) if e == first["name"]
    ]
    np.testing.assert_allclose(mine, first["per_plant"]["objective"])
    assert "| 1 | " + first["name"] in (out / "leaderboard.md").read_text(encoding="utf-8")


def test_the_same_file_gives_the_same_leaderboard(small, tmp_path) -> None:
    folder, out = small
    again = tmp_path / "again"
    assert main(["league", str(folder / "small.toml"), "--out", str(again), "--quiet"]) == 0
    assert _comparable(_board(again)) == _comparable(_board(out))


def test_a_league_stopped_inside_an_entry_resumes_to_the_same_leaderboard(
    small, tmp_path, monkeypatch
) -> None:
    folder, out = small
    stopped = tmp_path / "stopped"
    real = command._run_entry

    def stop_in_the_second(entry, tuning, where, **kw):
        if entry.name == "ADRC":
            where.mkdir(parents=True)
            (where / "tuning.toml").write_text("half", encoding="utf-8")
            raise KeyboardInterrupt
        return real(entry, tuning, where, **kw)

    monkeypatch.setattr(command, "_run_entry", stop_in_the_second)
    code = main(["league", str(folder / "small.toml"), "--out", str(stopped), "--quiet"])
    assert code != 0
    assert (stopped / "entries" / "computed_torque" / "entry.json").is_file()
    assert not (stopped / "league.json").exists()
    monkeypatch.setattr(command, "_run_entry", real)
    argv = ["league", str(folder / "small.toml"), "--out", str(stopped), "--quiet"]
    assert main(argv) == 2  # without --resume, a league's folder is not taken over
    assert main([*argv, "--resume"]) == 0
    assert _comparable(_board(stopped)) == _comparable(_board(out))


BAD = {
    "unknown key": ("colour = 'red'\n", "colour"),
    "no entries": (
        'uncertainty = "seed_uncertain_30pct"\n[[objectives]]\nmetric = "late_max_error"\n',
        "entries",
    ),
    "two objectives": (
        SMALL.replace(
            '[[objectives]]\nmetric = "late_max_error"',
            '[[objectives]]\nmetric = "max_torque"\n[[objectives]]\nmetric = "late_max_error"',
        ),
        "exactly one",
    ),
    "a time budget": ("timeout = 10\n" + SMALL, "timeout"),
    "an entry without base": (
        SMALL.replace(
            'base = "seed_ct_uncertain"\n[[entries.parameters]]\ntype = "natural"',
            '[[entries.parameters]]\ntype = "natural"',
            1,
        ),
        "base",
    ),
    "an entry that changes the conditions": (
        SMALL.replace(
            'set = { "controller.vdot_source" = "difference" }',
            'set = { "simulation.delay_samples" = 0 }',
        ),
        "conditions",
    ),
    "a range that breaks the law": (
        SMALL.replace("low = 2.0\nhigh = 30.0", "low = -5.0\nhigh = 30.0"),
        "ADRC",
    ),
    "an unknown experiment": (
        SMALL.replace('base = "seed_ct_uncertain"', 'base = "nope"', 1),
        "nope",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_league_files_are_one_line_exit_2_and_no_folder(case, tmp_path, capsys) -> None:
    text, words = BAD[case]
    (tmp_path / "bad.toml").write_text(text, encoding="utf-8")
    code = main(["league", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and words in err, err
    assert not (tmp_path / "out").exists()


def test_the_shipped_leagues_are_checked_whole(tmp_path, monkeypatch, capsys) -> None:
    from robustarm.workflows.league import load_league

    assert {"two_link_30pct", "panda_20pct", "gen3"} == set(shipped_leagues())
    for name in ("two_link_30pct", "panda_20pct"):
        loaded = load_league(shipped_leagues()[name])
        assert len(loaded.tunings) == len(loaded.file.entries) >= 7
        assert len({t.file.samples for t in loaded.tunings}) == 1
        assert len({t.file.campaign.distributions for t in loaded.tunings}) == 1
    # the Gen3 league reads identify's output: without it, one line naming what is missing
    monkeypatch.chdir(tmp_path)
    assert main(["league", "gen3", "--out", "out"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "gen3/ident/campaign.toml" in err, err
    assert not (tmp_path / "out").exists()


def test_an_entry_with_no_feasible_trial_is_scored_as_it_starts(tmp_path) -> None:
    """No trial meets the constraint and the start is no point of the space (a shared gain
    over joints that differ): the entry is the starting design, and the board says so."""
    text = SMALL.replace(
        '[[constraints]]\nmetric = "diverged"\nmax = 0\nat = "every"',
        '[[constraints]]\nmetric = "max_torque"\nmax = 1.0\nat = "every"',
    )
    text = text.replace("omega_c = [8.0, 8.0]", "omega_c = [8.0, 9.0]").replace(
        "per_joint = true", "shared = true"
    )
    text = text.replace("trials = 4", "trials = 2")
    (tmp_path / "hard.toml").write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["league", str(tmp_path / "hard.toml"), "--out", str(out), "--quiet"]) == 0
    adrc = next(e for e in _board(out)["entries"] if e["name"] == "ADRC")
    assert adrc["feasible_trial"] is False and adrc["params"] is None
    assert not adrc["holdout"]["feasible"]
    assert "none feasible" in (out / "leaderboard.md").read_text(encoding="utf-8")


HOSTILE = "x */ #include <stdio.h> <script>alert(1)</script> | ../../etc & `rm -rf ~`"


def test_hostile_names_reach_no_code_html_or_path(tmp_path) -> None:
    """A league and an entry named to break out of a C comment, an HTML page, a Markdown row
    and a folder: the C comment, the page and the folder hold them as text."""
    text = SMALL.replace('name = "small"', f'name = "{HOSTILE}"')
    start = text.index("[[entries]]")
    text = text[:start] + (f'[[entries]]\nname = "{HOSTILE}"\nbase = "seed_ct_uncertain"\n')
    (tmp_path / "hostile.toml").write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["league", str(tmp_path / "hostile.toml"), "--out", str(out), "--quiet"]) == 0
    (entry,) = (out / "entries").iterdir()
    assert entry.parent == out / "entries" and ".." not in entry.name and "/" not in entry.name
    html = (out / "leaderboard.html").read_text(encoding="utf-8")
    assert "<script>" not in html and "&lt;script&gt;" in html
    for c_file in (entry / "c").iterdir():
        code = c_file.read_text(encoding="utf-8")
        body = code.split("*/", 1)[1]  # after the provenance comment: no text of the file
        assert "#include <stdio.h>" not in body.replace('#include "', "")
        assert "alert" not in body
    row = next(line for line in (out / "leaderboard.md").read_text(encoding="utf-8").splitlines()
               if line.startswith("| 1 |"))  # fmt: skip
    assert row.count(" | ") == 8  # the name's "|" is escaped: the row keeps its 9 cells


@pytest.mark.parametrize("where", ["name", "entries"])
def test_a_name_with_a_line_break_is_one_line_exit_2(where, tmp_path, capsys) -> None:
    if where == "name":
        text = SMALL.replace('name = "small"', 'name = "a\\nb"')
    else:
        text = SMALL.replace('name = "ADRC"', 'name = "AD\\nRC"')
    (tmp_path / "bad.toml").write_text(text, encoding="utf-8")
    assert main(["league", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "out")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_devices_fifos_and_a_users_folder_are_refused(tmp_path, capsys) -> None:
    import os

    fifo = tmp_path / "league.toml"
    os.mkfifo(fifo)
    (tmp_path / "good.toml").write_text(SMALL, encoding="utf-8")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("my own", encoding="utf-8")
    for argv in (["/dev/zero", "--out", str(tmp_path / "o1")],
                 [str(fifo), "--out", str(tmp_path / "o2")],
                 [str(tmp_path / "good.toml"), "--out", str(mine)]):  # fmt: skip
        assert main(["league", *argv]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "o1").exists() and not (tmp_path / "o2").exists()
    assert sorted(p.name for p in mine.iterdir()) == ["notes.txt"]
    assert (mine / "notes.txt").read_text(encoding="utf-8") == "my own"
