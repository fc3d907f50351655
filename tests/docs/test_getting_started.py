"""docs/getting-started.md, followed literally in a fresh clone (slow: an install and three runs).

Every ```bash block of the page runs, in order, as written, in one shell from the root of a
fresh ``git clone`` of this repository. What the test arranges around the commands, and why:

* The install block (``python3 -m venv .venv && .venv/bin/pip install -q .``) runs as written,
  reusing this environment's packages: before it, the clone's ``.venv`` gets a ``.pth`` naming
  a folder of links to the running environment's installed packages (robustarm and pip left
  out). pip then installs robustarm from the clone, non-editable, and finds every dependency
  already there: it fetches only the build backend (flit_core, into its isolated build
  environment, as scripts/check.sh's install does), so the step takes seconds instead of
  minutes of downloads. The page's commands allow this because they create the venv in place
  and install ``.``; nothing on the page is changed.
* The compiled loops' cache is the user's (``$ROBUSTARM_CACHE`` or ``~/.cache/robustarm``, as
  for any command): a loop is named by the generator's sources, which the fresh install has
  byte for byte, so what the suite built is found; otherwise the first run compiles it (a
  second or so).
* The ```text blocks (the README's full reproduction and ``scripts/check.sh``) are not run: the
  second is the suite this test is part of; the first is timed in docs/figures.md.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "getting-started.md"


def bash_blocks(text: str) -> list[str]:
    return [m.strip() for m in re.findall(r"^```bash\n(.*?)^```", text, flags=re.M | re.S)]


def test_the_page_has_the_commands_a_newcomer_needs() -> None:
    blocks = bash_blocks(PAGE.read_text(encoding="utf-8"))
    assert blocks[0] == "python3 -m venv .venv && .venv/bin/pip install -q ."
    assert any("robustarm run" in b for b in blocks)
    assert any("robustarm reproduce" in b for b in blocks)


def _installed_packages_without_robustarm(target: Path) -> Path:
    """A folder of links to this environment's site-packages entries but robustarm's and pip's."""
    site = Path(sysconfig.get_paths()["purelib"])
    target.mkdir()
    for entry in site.iterdir():
        name = entry.name.lower()
        # pip left out too: the venv's own pip is what ensurepip installs (it skips a pip it sees)
        if name.startswith(("robustarm", "__editable__", "_robustarm", "pip")) or name.endswith(
            ".pth"
        ):
            continue
        (target / entry.name).symlink_to(entry)
    return target


def _package_files(folder: Path) -> set[Path]:
    """The files of a package folder (src/robustarm of a clone, or an installed robustarm),
    relative to it, bytecode left out."""
    return {p.relative_to(folder) for p in folder.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts}  # fmt: skip


@pytest.mark.slow
def test_getting_started_commands_work_in_a_fresh_clone(tmp_path: Path) -> None:
    if shutil.which("git") is None or shutil.which("python3") is None:
        pytest.skip("needs git and python3 on PATH")
    clone = tmp_path / "robustarm"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    ask = "import sys; print(f'python{sys.version_info[0]}.{sys.version_info[1]}')"
    found = subprocess.run(
        ["python3", "-c", ask], capture_output=True, text=True, check=True
    ).stdout.strip()
    if found != version:
        pytest.skip(f"python3 is {found}, this environment {version}: its packages do not fit")
    site = clone / ".venv" / "lib" / version / "site-packages"
    site.mkdir(parents=True)
    packages = _installed_packages_without_robustarm(tmp_path / "packages")
    (site / "reuse_installed_packages.pth").write_text(f"{packages}\n", encoding="utf-8")
    env = {
        **{k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))},
        "PIP_DISABLE_PIP_VERSION_CHECK": "1",
        "MPLBACKEND": "Agg",
    }
    script = "set -euo pipefail\n" + "\n".join(bash_blocks(PAGE.read_text(encoding="utf-8")))
    done = subprocess.run(
        ["bash", "-c", script], cwd=clone, env=env, capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    installed = subprocess.run(
        [str(clone / ".venv/bin/python"), "-c", "import robustarm; print(robustarm.__file__)"],
        capture_output=True, text=True, env=env, check=True,
    ).stdout  # fmt: skip
    assert str(clone / ".venv") in installed  # the clone's install, not this environment's
    # the installed copy holds every file of the package folder (the shipped leagues had been
    # left out of it once, by a package-data list that named the other folders)
    package = Path(installed.strip()).parent
    shipped = _package_files(clone / "src" / "robustarm")
    missing = shipped - _package_files(package)
    assert len(shipped) > 200 and not missing, missing
    first = clone / "runs" / "first"
    for name in ("config.toml", "series.npz", "metrics.json", "error.png", "rho.png"):
        assert (first / name).is_file(), name
    assert (clone / "runs" / "k15" / "config.toml").read_text().count("rate = 15.0") == 1
    assert (clone / "out" / "fig3_10" / "fig3_10.png").is_file()
    # `ls runs/first` printed the folder the page's table describes
    assert "series.npz" in done.stdout
