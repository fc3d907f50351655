"""Self-contained HTML reports of run, figure, reproduce and campaign-like folders: valid HTML,
every image a data: URI, nothing to fetch, all file text escaped; and a headless browser
renders one."""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from robustarm.config import ConfigError, load_experiment
from robustarm.experiments import FIGURES, bundled_experiments
from robustarm.output.animate import animate_run
from robustarm.output.folders import atomic_folder
from robustarm.output.report import folder_kind, write_index, write_report
from robustarm.output.report.html import data_uri, esc
from robustarm.output.report.markdown import markdown_to_html
from robustarm.workflows.run import run_experiment, write_run

VOID = {"meta", "img", "br", "hr", "input", "link", "source"}


class Page(HTMLParser):
    """Collects every tag's attributes and checks that non-void elements nest properly."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.open: list[str] = []
        self.errors: list[str] = []
        self.attrs: list[tuple[str, str, str]] = []  # (tag, attribute, value)
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.attrs += [(tag, name, value or "") for name, value in attrs]
        if tag not in VOID:
            self.open.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if not self.open or self.open[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.open[-1:] or 'nothing'}")
        else:
            self.open.pop()

    def handle_data(self, data: str) -> None:
        self.text.append(data)

    def values(self, tag: str, attribute: str) -> list[str]:
        return [v for t, a, v in self.attrs if t == tag and a == attribute]


def check_self_contained(path: Path) -> Page:
    """Parse a report and check it is well formed and fetches nothing."""
    html = path.read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>")
    page = Page()
    page.feed(html)
    page.close()
    assert page.errors == [] and page.open == [], (page.errors, page.open)
    images = page.values("img", "src")
    assert images and all(src.startswith("data:image/") for src in images)
    assert not re.search(r"(?:https?|ftp|wss?):", html, re.IGNORECASE)
    assert "url(" not in html and "@import" not in html  # no CSS fetches either
    for _, name, value in page.attrs:
        if name in ("src", "href"):
            assert value.startswith("data:") or not re.match(r"[a-z]+:|/", value), value
    assert not page.values("script", "src") and "<script" not in html and "<link" not in html
    return page


def make_run(folder: Path, experiment: str, t_final: float) -> Path:
    config = load_experiment(bundled_experiments()[experiment], (f"simulation.t_final={t_final}",))
    built, result = run_experiment(config)
    with atomic_folder(folder, kind="run") as tmp:
        write_run(tmp, built, result)
    return folder


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A robust run with a payload mismatch and its animation."""
    folder = make_run(tmp_path_factory.mktemp("report") / "run", "seed_robust_payload", 0.5)
    animate_run(folder, folder / "animation.gif", fps=10, progress=False)
    return folder


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``robustarm reproduce fig3_18`` (two runs and a comparison), as a user runs it."""
    out = tmp_path_factory.mktemp("reproduce") / "out"
    done = subprocess.run(
        [sys.executable, "-m", "robustarm", "reproduce", "fig3_18", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return out


def png(path: Path) -> None:
    fig = Figure(figsize=(4, 3))
    fig.add_subplot().plot([0, 1], [0, 1])
    fig.savefig(path, dpi=50)


@pytest.fixture
def campaign_like(tmp_path: Path) -> Path:
    """A folder shaped like a campaign's: manifest, Parquet parts, summary plots and tables,
    with markup in its text that must come out escaped."""
    folder = tmp_path / "campaign"
    (folder / "parts").mkdir(parents=True)
    (folder / "summary").mkdir()
    manifest = {"format": 1, "fingerprint": "f00d", "campaign": {"name": "<b>payload</b>"}}
    (folder / "campaign.json").write_text(json.dumps(manifest), encoding="utf-8")
    (folder / "campaign.toml").write_text('name = "<script>alert(1)</script>"\n', "utf-8")
    (folder / "parts" / "part-00000000-00000001.parquet").write_bytes(b"PAR1 not read PAR1")
    (folder / "summary" / "summary.txt").write_text("point  late error\n0  <1e-3\n", "utf-8")
    (folder / "summary" / "stats.csv").write_text("point,median [rad]\n<i>0</i>,1e-3\n", "utf-8")
    (folder / "summary" / "notes.md").write_text(
        "# Notes\n\n| a | b |\n|---|---|\n| <img src=x onerror=alert(1)> | `c|d` |\n", "utf-8"
    )
    png(folder / "summary" / "late_error.png")
    return folder


@pytest.mark.slow
def test_run_report(run_folder: Path) -> None:
    path = write_report(run_folder)
    assert path == run_folder / "report.html"
    page = check_self_contained(path)
    text = " ".join(page.text)
    for expected in (
        "Run seed_robust_payload",
        "Plant vs controller's model",
        "Eigenvalues of H̃",
        "Lyapunov matrix Q",
        "late_rms_error",
        "joint 1",
        "error.png",
        "rho.png",
        "ideal (every condition off)",
    ):
        assert expected in text, expected
    images = page.values("img", "src")
    assert any(src.startswith("data:image/gif;base64,") for src in images)  # the animation
    assert len(images) >= 6  # error, torque, phase, rho, vdot plots and the GIF
    html = path.read_text(encoding="utf-8")
    assert 'class="differs"><td>m_p</td>' in html  # the payload: 1 kg vs the model's 0.5 kg


@pytest.mark.slow
def test_figure_reports_and_index(reproduced: Path) -> None:
    # `robustarm reproduce` ends with a report per figure and the index.
    report = reproduced / "fig3_18" / "report.html"
    page = check_self_contained(report)
    text = " ".join(page.text)
    assert FIGURES["fig3_18"].caption in text
    assert "Run seed_pdplus_payload" in text and "Run seed_robust_payload" in text
    html = report.read_text(encoding="utf-8")
    assert re.search(r"<td>PD\+</td><td>never</td>", html)  # comparison.md as a table
    assert "late max |e| [rad]" in text  # its escaped bars read as bars
    index = check_self_contained(reproduced / "index.html")
    assert index.values("a", "href") == ["fig3_18/report.html"] * 2
    assert FIGURES["fig3_18"].caption in " ".join(index.text)
    # Reporting the whole output folder rewrites the figure reports and returns the index.
    assert write_report(reproduced) == reproduced / "index.html"
    assert write_index(reproduced) == reproduced / "index.html"
    assert folder_kind(reproduced / "fig3_18") == "figure"


def test_campaign_like_folder(campaign_like: Path) -> None:
    assert folder_kind(campaign_like) == "campaign"
    page = check_self_contained(write_report(campaign_like))
    text = " ".join(page.text)
    assert "Campaign <b>payload</b>" in text  # the name, shown as text
    assert "part-00000000-00000001.parquet" in text
    assert "median [rad]" in text and "<i>0</i>" in text and "point  late error" in text
    html = (campaign_like / "report.html").read_text(encoding="utf-8")
    for markup in ("<b>payload", "<i>0", "<img src=x", "<script>alert"):
        assert markup not in html, markup
    assert len(page.values("img", "src")) == 1


def test_any_folder_of_pngs_and_tables(tmp_path: Path) -> None:
    png(tmp_path / "plot.png")
    (tmp_path / "table.csv").write_text("x [m],y [m]\n1,2\n", encoding="utf-8")
    assert folder_kind(tmp_path) == "files"
    page = check_self_contained(write_report(tmp_path))
    assert "x [m]" in page.text


@pytest.mark.slow
def test_bad_folders_name_the_path(run_folder: Path, tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    (tmp_path / "code").mkdir()
    (tmp_path / "code" / "a.py").write_text("print('hi')\n", encoding="utf-8")
    for folder in (tmp_path / "empty", tmp_path / "code", tmp_path / "nowhere"):
        with pytest.raises(ConfigError, match=re.escape(str(folder))):
            write_report(folder)
    broken = tmp_path / "broken"
    broken.mkdir()
    for name in ("config.toml", "metrics.json"):
        shutil.copy(run_folder / name, broken / name)
    with pytest.raises(ConfigError, match=r"broken/series\.npz"):
        write_report(broken)
    # An object array can only be read by unpickling, which robustarm never does.
    np.savez(broken / "series.npz", t=np.array([0.0, 1.0]), q=np.array([None, 1], object))
    with pytest.raises(ConfigError, match=r"broken/series\.npz: cannot read"):
        write_report(broken)
    # Junk named .npz: said to be no archive (np.load alone would talk about pickles).
    (broken / "series.npz").write_bytes(b"junk, not a zip archive")
    with pytest.raises(ConfigError, match=r"not a NumPy \.npz archive") as info:
        write_report(broken)
    assert "pickle" not in str(info.value)
    with pytest.raises(ConfigError, match="no figure folders"):
        write_index(tmp_path)

    def cli(*args: str) -> subprocess.CompletedProcess[str]:
        command = [sys.executable, "-m", "robustarm", "report", *args]
        return subprocess.run(command, capture_output=True, text=True, timeout=120)

    assert "report.html" in cli("--help").stdout
    bad = cli(str(tmp_path / "empty"))
    assert bad.returncode == 2 and str(tmp_path / "empty") in bad.stderr


def test_markdown_is_escaped_and_tables_render() -> None:
    out = markdown_to_html("## a <b>\n\n| x \\| y | `<z>` |\n|---|---|\n| **1** | 2 |\n")
    assert out.startswith("<h2>a &lt;b&gt;</h2>")
    assert "<th>x | y</th><th><code>&lt;z&gt;</code></th>" in out
    assert "<td><strong>1</strong></td>" in out
    assert esc('"<&>') == "&quot;&lt;&amp;&gt;"


def chromium() -> str | None:
    return shutil.which("chromium")


@pytest.mark.skipif(
    chromium() is None,
    reason="chromium is not installed (Debian: apt-get install -y chromium); "
    "the browser rendering check is skipped",
)
def test_report_renders_in_headless_chromium(run_folder: Path, tmp_path: Path) -> None:
    report = write_report(run_folder)
    shot = tmp_path / "report.png"
    subprocess.run(
        [
            str(chromium()),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={tmp_path / 'profile'}",
            f"--screenshot={shot}",
            "--window-size=1280,2000",
            report.resolve().as_uri(),
        ],
        capture_output=True,
        timeout=120,
    )
    assert shot.is_file(), "chromium wrote no screenshot"
    with Image.open(shot) as image:
        assert image.size == (1280, 2000)
        pixels = np.asarray(image.convert("RGB"))
    ink = (pixels < 200).any(axis=-1).mean()  # share of pixels that are not near-white
    assert ink > 0.02, f"the page looks blank ({ink:.1%} ink)"
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50  # text, tables and a plot


def test_a_symlinked_file_is_never_embedded(tmp_path: Path) -> None:
    secret = tmp_path / "secret.png"
    png(secret)
    folder = tmp_path / "received"
    folder.mkdir()
    (folder / "plot.png").symlink_to(secret)
    with pytest.raises(ConfigError, match="symbolic link"):
        data_uri(folder / "plot.png")
    html = write_report(folder).read_text(encoding="utf-8")
    assert "plot.png: not embedded — a symbolic link" in html
    assert base64.b64encode(secret.read_bytes()).decode("ascii")[:40] not in html


@pytest.mark.slow
def test_a_run_on_real_arm_conditions_says_which(tmp_path: Path) -> None:
    folder = make_run(tmp_path / "noisy", "seed_noisy", 0.05)
    text = " ".join(check_self_contained(write_report(folder)).text)
    for expected in ("encoder step", "|τ| <= [1500, 800] N·m", "payload -> 10 kg at t = 5 s"):
        assert expected in text, expected
