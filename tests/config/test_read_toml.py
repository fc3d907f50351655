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
    with pytest.raises(ConfigError, match=f"cannot read the {what}"):
        read(tmp_path / "missing.toml")
    latin = tmp_path / "latin.toml"
    latin.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(ConfigError, match=f"not UTF-8 text \\(expected a TOML {what}\\)"):
        read(latin)
    broken = tmp_path / "broken.toml"
    broken.write_text("name = [1, 2\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="not valid TOML"):
        read(broken)
