"""`robustarm report` of a folder someone sent: nothing outside it is read, sizes are bounded
before reading (issue: security and data safety of the new commands, item 2)."""

from __future__ import annotations

import io
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main
from robustarm.config import ConfigError
from robustarm.output.report import TEXT_SHOWN, write_report
from robustarm.resources import InputError, check_npz

SECRET = "TOP-SECRET-LINE"


@pytest.fixture
def secret(tmp_path: Path) -> Path:
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.txt").write_text(SECRET, encoding="utf-8")
    (outside / "secret.md").write_text(f"# {SECRET}", encoding="utf-8")
    return outside


def _png(path: Path) -> None:
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 16)


def test_links_out_of_the_folder_are_not_followed(tmp_path: Path, secret: Path) -> None:
    sent = tmp_path / "sent"
    sent.mkdir()
    _png(sent / "plot.png")
    (sent / "notes.txt").symlink_to(secret / "secret.txt")
    (sent / "readme.md").symlink_to(secret / "secret.md")
    (sent / "table.csv").symlink_to("/etc/passwd")
    (sent / "sub").symlink_to(secret, target_is_directory=True)
    os.mkfifo(sent / "fifo.txt")  # would block a plain read
    page = write_report(sent).read_text(encoding="utf-8")
    assert SECRET not in page and "root:" not in page
    assert "notes.txt: not read — a symbolic link" in page
    assert "fifo.txt" not in page  # neither file nor link: left out, never opened (no hang)


def test_a_run_folder_whose_files_are_links_is_refused(tmp_path: Path, secret: Path) -> None:
    run = tmp_path / "run"
    assert main(["run", "seed_ct_small_gains", "--set", "simulation.t_final=0.05", "--out",
                 str(run)]) == 0  # fmt: skip
    (run / "config.toml").unlink()
    (run / "config.toml").symlink_to(secret / "secret.txt")
    with pytest.raises(ConfigError, match=r"config\.toml: missing, a link or not a file"):
        write_report(run)


def test_a_run_config_naming_a_file_outside_is_not_built(tmp_path: Path, secret: Path) -> None:
    run = tmp_path / "run"
    assert main(["run", "seed_ct_small_gains", "--set", "simulation.t_final=0.05", "--out",
                 str(run)]) == 0  # fmt: skip
    config = (run / "config.toml").read_text(encoding="utf-8")
    config = config.replace("[model]\n", f'[model]\nfile = "{secret / "arm.urdf"}"\n', 1)
    (run / "config.toml").write_text(config, encoding="utf-8")
    page = write_report(run).read_text(encoding="utf-8")
    assert "outside the folder; not read" in page


def test_a_large_text_part_shows_its_head_only(tmp_path: Path) -> None:
    sent = tmp_path / "sent"
    sent.mkdir()
    _png(sent / "plot.png")
    with (sent / "big.csv").open("w", encoding="utf-8") as f:
        f.write("a,b\n")
        f.write("1,2\n" * (TEXT_SHOWN // 4 + 1000))  # over the bound: only its head is read
    page = write_report(sent).read_text(encoding="utf-8")
    assert "big.csv: the first 1 MiB of" in page


def _npz_declaring(path: Path, shape: tuple[int, ...]) -> None:
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": shape}
    )
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("q.npy", header.getvalue())  # the header alone, no data


def test_an_npz_declaring_gigabytes_is_refused_before_any_allocation(tmp_path: Path) -> None:
    bomb = tmp_path / "series.npz"
    _npz_declaring(bomb, (1_000_000_000,))  # 8 GB declared in a file of a few hundred bytes
    assert bomb.stat().st_size < 2000
    with pytest.raises(InputError, match=r"declare 7\.45 GiB, over the"):
        check_npz(bomb, limit=2**30)
    t = tmp_path / "log"
    t.mkdir()
    (t / "series.npz").write_bytes(bomb.read_bytes())
    assert main(["identify", str(t), "--robot", "two_link", "--out", str(tmp_path / "o")]) == 2
