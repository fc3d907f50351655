"""Every file a user gives is read by one function: the same messages for each kind of file."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from robustarm.config import ConfigError, load_experiment
from robustarm.workflows.campaign.schema import read_campaign_file
from robustarm.workflows.tune.schema import read_tuning_file

READERS: list[tuple[Callable[[Path], Any], str]] = [
    (load_experiment, "experiment file"),
    (read_campaign_file, "campaign file"),
    (read_tuning_file, "tuning file"),
]


@pytest.mark.parametrize(("read", "what"), READERS, ids=[w for _, w in READERS])
def test_unreadable_not_utf8_and_not_toml_are_one_line_each(read, what, tmp_path) -> None:
    with pytest.raises(ConfigError, match=f"the {what} .*missing.toml: no such file"):
        read(tmp_path / "missing.toml")
    latin = tmp_path / "latin.toml"
    latin.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(ConfigError, match=r"not UTF-8 text \(byte 0xe9 at offset 11\)"):
        read(latin)
    broken = tmp_path / "broken.toml"
    broken.write_text("name = [1, 2\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="not valid TOML"):
        read(broken)


@pytest.mark.parametrize(("read", "what"), READERS, ids=[w for _, w in READERS])
def test_files_that_are_not_files_are_refused_before_reading(read, what, tmp_path) -> None:
    """A folder, a FIFO (which would block), a device (/dev/zero never ends), an empty file, a
    file over the size bound, arrays nested 600 deep: one message each, nothing read whole."""
    import os

    from robustarm.resources import TEXT_LIMIT

    with pytest.raises(ConfigError, match="a folder, expected a file"):
        read(tmp_path)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="a FIFO, expected a file"):
        read(fifo)
    with pytest.raises(ConfigError, match="a device, expected a file"):
        read(Path("/dev/zero"))
    empty = tmp_path / "empty.toml"
    empty.write_text("", encoding="utf-8")
    with pytest.raises(ConfigError, match=f"empty \\(expected a TOML {what}\\)"):
        read(empty)
    big = tmp_path / "big.toml"
    with big.open("wb") as f:
        f.truncate(TEXT_LIMIT + 1)  # sparse: no disk used
    with pytest.raises(ConfigError, match="over the 32 MiB such a file may have"):
        read(big)
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 600 + "]" * 600 + "\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="nested too deeply"):
        read(deep)
