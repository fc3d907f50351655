"""What the pages show stays true: their experiment files load, their commands parse with the
real command line and name things that exist, and the figures a reader can check are the ones
the program prints.

getting-started.md runs whole in a fresh clone (test_getting_started.py); the other pages'
commands write folders, compile and tune for minutes, so here each one is parsed by the
command line's own parser (an unknown option or command fails), its bundled experiment or
campaign resolved and its ``--set`` overrides applied to it (a key the program refuses fails),
and the cheap ones with a printed figure are run.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from robustarm.cli import build_parser
from robustarm.config import load_experiment
from robustarm.experiments import bundled_experiments
from robustarm.workflows.campaign.shipped import resolve_campaign
from tests.cli.in_process import robustarm

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
PAGES = sorted(p for p in DOCS.rglob("*.md") if "reference" not in p.parts)
EXPERIMENT_COMMANDS = {"run", "info", "export", "animate"}


def blocks(page: Path, language: str) -> list[str]:
    text = page.read_text(encoding="utf-8")
    return [m for m in re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.M | re.S)]


def shown_commands() -> list[tuple[str, list[str]]]:
    """(page, argv after ``robustarm``) of every robustarm command in a bash block."""
    found = []
    for page in PAGES:
        for block in blocks(page, "bash"):
            for line in block.replace("\\\n", " ").splitlines():
                words = shlex.split(line, comments=True)
                starts = [i for i, w in enumerate(words) if w.endswith("robustarm")]
                for i in starts:  # `a && b`, `a; b`, `a | b`: each command on its own
                    ends = [j for j in range(i, len(words)) if words[j] in ("&&", ";", "|")]
                    command = words[i + 1 : ends[0] if ends else len(words)]
                    found.append((str(page.relative_to(ROOT)), command))
    return found


def _sets(argv: list[str]) -> tuple[str, ...]:
    return tuple(argv[i + 1] for i, word in enumerate(argv) if word == "--set")


def test_pages_show_commands() -> None:
    pages = {page for page, _ in shown_commands()}
    assert {"docs/tour.md", "docs/identification.md", "docs/export.md"} <= pages


def _id(value: str | list[str]) -> str:
    return value if isinstance(value, str) else shlex.join(value)[:60]


@pytest.mark.parametrize(("page", "argv"), shown_commands(), ids=_id)
def test_a_shown_command_parses_and_names_what_exists(page: str, argv: list[str]) -> None:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        pytest.fail(f"{page}: robustarm {shlex.join(argv)} does not parse (exit {exc.code})")
    name = getattr(args, "experiment", None)
    bundled = isinstance(name, str) and not name.endswith(".toml")
    if args.command in EXPERIMENT_COMMANDS and bundled:  # it exists and takes the page's --set
        assert name in bundled_experiments(), f"{page}: no bundled experiment {name!r}"
        load_experiment(bundled_experiments()[name], _sets(argv))
    if args.command == "campaign" and getattr(args, "file", None) not in (None, "FILE", "summary"):
        file = str(args.file)
        if file.endswith(".toml") and "/" in file and not file.startswith("src/"):
            return  # a user's file (ident/campaign.toml, written by the page's earlier step)
        assert resolve_campaign(file).is_file() or (ROOT / file).is_file(), f"{page}: {file}"


def _experiment_blocks() -> list[tuple[str, str]]:
    return [
        (str(page.relative_to(ROOT)), block)
        for page in PAGES
        for block in blocks(page, "toml")
        if "[plant]" in block and "[controller]" in block and "[[distributions]]" not in block
    ]


def test_pages_show_experiment_files() -> None:
    assert any(page == "docs/tour.md" for page, _ in _experiment_blocks())


@pytest.mark.parametrize(("page", "block"), _experiment_blocks(), ids=lambda v: v[:24])
def test_a_shown_experiment_file_loads(tmp_path: Path, page: str, block: str) -> None:
    path = tmp_path / "shown.toml"
    path.write_text(block, encoding="utf-8")
    load_experiment(path)  # a key the program refuses raises, naming it


def test_no_page_installs_an_extra_from_pypi() -> None:
    """robustarm is not on PyPI: an extra is installed from the clone (".[tune]")."""
    for page in [*PAGES, ROOT / "README.md"]:
        assert "robustarm[" not in page.read_text(encoding="utf-8"), page


def _quick_start_row(page: Path) -> str:
    # the row whose first cell names the command (other rows may mention it in their text)
    lines = page.read_text(encoding="utf-8").splitlines()
    rows = [r for r in lines if r.startswith("| the first Quick-start command")]
    assert len(rows) == 1, page
    return rows[0].split("|")[2].strip()


def test_the_readme_and_the_figures_page_give_one_time_for_the_first_command() -> None:
    readme, figures = _quick_start_row(ROOT / "README.md"), _quick_start_row(DOCS / "figures.md")
    first = re.match(r"\d+ min \d+ s", readme)
    assert first is not None and figures.startswith(first[0]), (readme, figures)


@pytest.mark.slow
def test_excite_prints_the_condition_numbers_the_page_gives(tmp_path: Path) -> None:
    """identification.md's two-link row, from the command the page shows."""
    page = (DOCS / "identification.md").read_text(encoding="utf-8")
    row = next(r for r in page.splitlines() if r.startswith("| two_link (k_r = 100)"))
    plain, designed = (c.strip() for c in row.split("|")[2:4])
    low, high = (float(v) for v in re.findall(r"[\d.]+", designed)[:2])
    argv = next(a for _, a in shown_commands() if a[0] == "excite")
    argv = [*argv[: argv.index("--out")], "--out", str(tmp_path / "traj.toml")]
    done = robustarm(*argv)  # in this process: tests/cli/in_process.py
    assert done.returncode == 0, done.stderr
    printed = re.search(r"cond\(W_b\) = ([\d.]+) \(a plain sinusoid of the same limits: ([\d.]+)\)",
                        done.stdout)  # fmt: skip
    assert printed is not None, done.stdout
    assert printed[2] == plain  # no search: the same on every machine
    assert low <= float(printed[1]) <= high  # a local search: the page gives the range seen


def test_the_pages_stand_alone() -> None:
    """No page points at files a user of the repository does not have (the workplace's shared/
    folder): the study is cited by its title, the design guide lives in docs/."""
    for page in [*PAGES, ROOT / "README.md"]:
        text = page.read_text(encoding="utf-8")
        assert "shared/" not in text and "DESIGN.md" not in text, page
