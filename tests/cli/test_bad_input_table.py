"""Bad input to every command: one line on stderr naming what was wrong, exit status 2, no
traceback, nothing written, nothing of the user's changed (issue: security and data safety of
the new commands). Each case is the command line a user could type, run in this process."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main

Case = Callable[[Path], tuple[list[str], str]]  # tmp folder -> (argv, words the line must hold)


def _csv(path: Path, header: str, rows: np.ndarray | str) -> Path:
    if isinstance(rows, str):
        path.write_text(header + "\n" + rows, encoding="utf-8")
    else:
        np.savetxt(path, rows, delimiter=",", header=header, comments="")
    return path


def _good_log(tmp: Path) -> Path:
    t = np.arange(300) * 1e-3
    return _csv(tmp / "log.csv", "t,q1,q2,tau1,tau2", np.column_stack([t, t, t, t, t]))


def _fifo(tmp: Path, name: str) -> Path:
    os.mkfifo(tmp / name)
    return tmp / name


def _deep(tmp: Path) -> Path:
    path = tmp / "deep.toml"
    path.write_text("x = " + "[" * 600 + "]" * 600 + "\n", encoding="utf-8")
    return path


def _empty(tmp: Path, name: str = "empty.toml") -> Path:
    (tmp / name).write_text("", encoding="utf-8")
    return tmp / name


def _sqlite_garbage(tmp: Path) -> Path:
    """A tuning folder (robustarm's marker) whose study.sqlite is random bytes."""
    from robustarm.output.folders import write_marker

    folder = tmp / "tuned"
    folder.mkdir()
    (folder / "study.sqlite").write_bytes(os.urandom(4096))
    write_marker(folder, [], "tune")
    return folder


def _tuning_folder(tmp: Path) -> Path:
    from robustarm.output.folders import write_marker

    folder = tmp / "tuned"
    folder.mkdir()
    for name in ("study.sqlite", "best.toml", "tuning.json"):
        (folder / name).write_text("theirs", encoding="utf-8")
    write_marker(folder, ["study.sqlite", "best.toml", "tuning.json"], "tune")
    return folder


OUT = "out"  # every case's --out, under tmp: it must not exist afterwards
RUN = ["run", "seed_ct_small_gains", "--set", "simulation.t_final=0.01"]
CASES: dict[str, Case] = {
    "run: a device": lambda t: (["run", "/dev/zero", "--out", str(t / OUT)], "a device"),
    "run: a FIFO": lambda t: (["run", str(_fifo(t, "e.toml")), "--out", str(t / OUT)], "a FIFO"),
    "run: an empty file": lambda t: (["run", str(_empty(t)), "--out", str(t / OUT)], "empty"),
    "run: nested 600 deep": lambda t: (["run", str(_deep(t)), "--out", str(t / OUT)],
                                       "nested too deeply"),
    "run: --set nested": lambda t: ([*RUN, "--set", "model.params=" + "[" * 600 + "]" * 600,
                                     "--out", str(t / OUT)], "nested too deeply"),
    "run: a 401-digit float": lambda t: ([*RUN, "--set", "simulation.t_final=1" + "0" * 400,
                                          "--out", str(t / OUT)], "expected a finite number"),
    "run: --out under a file": lambda t: ([*RUN, "--out", str(_empty(t, "afile") / "sub")],
                                          "is a file, not a folder"),
    "run: --out a tuning folder": lambda t: ([*RUN, "--out", str(_tuning_folder(t))],
                                             "holds the output of robustarm tune"),
    "info: missing": lambda t: (["info", str(t / "nope.toml")], "no such file"),
    "compare: a device": lambda t: (["compare", "seed_ct_small_gains", "/dev/zero", "--out",
                                     str(t / OUT)], "a device"),
    "reproduce: unknown figure": lambda t: (["reproduce", "fig9_9", "--out", str(t / OUT)],
                                            "fig9_9"),
    "campaign: a device": lambda t: (["campaign", "/dev/zero", "--out", str(t / OUT)],
                                     "a device"),
    "campaign summary: not a campaign": lambda t: (["campaign", "summary", str(t)],
                                                   "not a campaign folder"),
    "campaign summary: a manifest that is a list": lambda t: (
        ["campaign", "summary", str(_manifest(t, "[]"))], "format 'list', expected 1"),
    "campaign summary: a manifest without its campaign": lambda t: (
        ["campaign", "summary", str(_manifest(t, '{"format": 1}'))], "no campaign in it"),
    "report: not a folder": lambda t: (["report", str(_empty(t, "x.txt"))], "not a folder"),
    "animate: not a run": lambda t: (["animate", str(t), "--out", str(t / "a.gif")], ""),
    "identify: not UTF-8": lambda t: (["identify", str(_latin(t)), "--robot", "two_link",
                                       "--out", str(t / OUT)], "not UTF-8 text (byte 0xe9"),
    "identify: a header only": lambda t: (["identify", str(_csv(t / "h.csv", "t,q1,q2,tau1,tau2",
                                                                "")), "--robot", "two_link",
                                           "--out", str(t / OUT)], "a header and no samples"),
    "identify: a long line": lambda t: (["identify", str(_csv(t / "l.csv", "t,q1,q2,tau1,tau2",
                                                              "0,1,2,3,4\n0.1,1,2,3,4,5\n")),
                                         "--robot", "two_link", "--out", str(t / OUT)],
                                        "line 3 has 6 values, the header 5"),
    "identify: stamps all equal": lambda t: (["identify", str(_csv(t / "s.csv",
                                                                   "t,q1,q2,tau1,tau2",
                                                                   np.zeros((50, 5)))),
                                              "--robot", "two_link", "--out", str(t / OUT)],
                                             "every time stamp is 0 s"),
    "identify: --trim -1": lambda t: (["identify", str(_good_log(t)), "--robot", "two_link",
                                       "--trim", "-1", "--out", str(t / OUT)], "trim = -1.0"),
    "identify: --param nosuch": lambda t: (["identify", str(_good_log(t)), "--robot",
                                            "two_link", "--param", "nosuch=1", "--out",
                                            str(t / OUT)], "expected one of I_l1"),
    "identify: a mapping naming missing columns": lambda t: (
        ["identify", str(_good_log(t)), "--robot", "two_link", "--columns",
         str(_mapping(t)), "--out", str(t / OUT)], "column Angle1 is missing"),
    "identify: --columns a device": lambda t: (["identify", str(_good_log(t)), "--robot",
                                                "two_link", "--columns", "/dev/zero", "--out",
                                                str(t / OUT)], "a device"),
    "excite: --harmonics 100000": lambda t: (["excite", "two_link", "--harmonics", "100000",
                                              "--out", str(t / OUT)], "1..50"),
    "excite: --period inf": lambda t: (["excite", "two_link", "--period", "inf", "--out",
                                        str(t / OUT)], "--period = inf"),
    "excite: --out a folder": lambda t: (["excite", "two_link", "--out", str(t)],
                                         "is a folder"),
    "excite: --out a file of the user's": lambda t: (["excite", "two_link", "--out",
                                                      str(_notes(t))], "not written by robustarm"),
    "tune: a device": lambda t: (["tune", "/dev/zero", "--out", str(t / OUT)], "a device"),
    "tune: a study that is not robustarm's": lambda t: (
        ["tune", "two_link_30pct", "--resume", "--trials", "1", "--out",
         str(_sqlite_garbage(t))], "not a study robustarm made"),
    "export: a device": lambda t: (["export", "/dev/zero", "--out", str(t / OUT)], "a device"),
    "export: the privileged V̇": lambda t: (["export", "seed_fixed_rho16", "--out",
                                           str(t / OUT)], "privileged"),
    "bench: unknown case": lambda t: (["bench", "--only", "nosuch", "--out", str(t / OUT)],
                                      "nosuch"),
}  # fmt: skip


def _notes(tmp: Path) -> Path:
    (tmp / "notes.txt").write_text("my notes", encoding="utf-8")
    return tmp / "notes.txt"


def _manifest(tmp: Path, text: str) -> Path:
    folder = tmp / "camp"
    folder.mkdir()
    (folder / "campaign.json").write_text(text, encoding="utf-8")
    return folder


def _latin(tmp: Path) -> Path:
    path = tmp / "latin.csv"
    path.write_bytes("t,q1,q2,tau1,tau2\n0,0,0,0,0\n# caf\xe9\n".encode("latin-1"))
    return path


def _mapping(tmp: Path) -> Path:
    path = tmp / "columns.toml"
    path.write_text('[log]\nq = "Angle{i}"\n', encoding="utf-8")
    return path


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): (b"" if p.is_fifo() else p.read_bytes())
        for p in sorted(folder.rglob("*"))
        if p.is_file() or p.is_fifo()
    }


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_one_line_exit_2_nothing_written(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv, words = CASES[case](tmp_path)
    before = _snapshot(tmp_path)
    status = main(argv)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert status == 2, (case, err)
    assert len(lines) == 1 and lines[0].startswith(f"robustarm {argv[0]}: error: "), err
    assert words in lines[0], (case, lines[0])
    assert not (tmp_path / OUT).exists()
    assert _snapshot(tmp_path) == before  # nothing of the user's changed, nothing added


def test_a_full_disk_is_one_line_and_leaves_no_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import errno

    def full(path: object, *args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(np, "savez_compressed", full)  # the run's series.npz
    assert main([*RUN, "--out", str(tmp_path / OUT)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("robustarm run: error: ") and err.endswith("No space left on device")
    assert list(tmp_path.iterdir()) == []  # no folder, no temporary beside it
