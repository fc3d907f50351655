"""`robustarm bench`: the suite ships in the package and writes where it is run from."""

from __future__ import annotations

from pathlib import Path

import pytest

from robustarm.cli import build_parser, main


def test_bench_writes_into_the_current_folder_by_default_never_into_the_package() -> None:
    args = build_parser().parse_args(["bench", "--quick"])
    assert args.out == Path("bench-results") and not args.out.is_absolute()
    assert args.quick and args.only is None


def test_an_unknown_bench_case_exits_2_naming_the_known_ones(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["bench", "--only", "nosuch", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "'nosuch'" in err and "two_link" in err and "controllers" in err
    assert not any(tmp_path.iterdir())  # nothing ran, nothing written


def test_the_help_of_only_names_every_case() -> None:
    from robustarm.bench.run import BENCHES

    parser = build_parser()
    bench = parser._subparsers._group_actions[0].choices["bench"]  # type: ignore[union-attr]
    (only,) = [a for a in bench._actions if "--only" in a.option_strings]
    assert only.help is not None
    assert [name for name in BENCHES if name not in only.help] == []
