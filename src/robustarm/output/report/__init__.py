"""``robustarm report``: one self-contained report.html for a robustarm output folder.

What the folder is decides what the report shows:

* a run folder (config.toml, series.npz, metrics.json, plots; :mod:`robustarm.output.report.run`);
* a ``robustarm reproduce`` figure folder (NOTES.md, the figure, comparison.md, run folders);
* a ``robustarm reproduce`` output folder: a report per figure folder and an index.html;
* a campaign folder (recognised by its campaign.json manifest; the campaign package and
  pyarrow are not needed: Parquet parts are listed, not read);
* a ``robustarm tune`` folder (recognised by tuning.json): its summary, plots and files (the
  study's SQLite file is listed, not read); or any folder of PNGs and Markdown / CSV tables:
  every image, table and text file in it.

Images are embedded (data URIs); the report needs no network and no other file.

A folder someone sent is data: the report reads only regular files inside it. A symbolic link
(robustarm writes none) is never followed, file or folder: it is listed as not read. A text part
(Markdown, CSV, text, JSON, TOML) shows at most its first :data:`TEXT_SHOWN` bytes, read no
further; an image or video over :data:`MEDIA_LIMIT` is listed, not embedded.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal
from urllib.parse import quote

from robustarm.config import ConfigError
from robustarm.experiments import FIGURES
from robustarm.output.folders import MARKER
from robustarm.output.report.html import (
    IMAGE_SUFFIXES,
    MEDIA_TYPES,
    Markup,
    csv_table,
    data_uri,
    details,
    esc,
    heading,
    join,
    media,
    paragraph,
    preformatted,
    read_head,
    read_part,
    table,
    write_page,
)
from robustarm.output.report.markdown import markdown_to_html
from robustarm.output.report.run import is_run_folder, run_section

REPORT = "report.html"
INDEX = "index.html"
# The manifest robustarm.workflows.campaign.storage writes into every campaign folder.
CAMPAIGN_MANIFEST = "campaign.json"
CAMPAIGN_SOURCE = "campaign.toml"
CAMPAIGN_SUMMARY = "summary"  # the folder `robustarm campaign summary` writes
TUNING = "tuning.json"  # what robustarm.workflows.tune.write puts in every tuning folder
# How deep a generic folder is searched for images and tables.
MAX_DEPTH = 3
REPORTABLE = (*IMAGE_SUFFIXES, ".md", ".csv")
TEXT_SHOWN = 2**20  # bytes of a text part read and shown (a 200 MB CSV took 2 GB to show 200 rows)

# Within a folder: the prose and summaries first, then tables, images, and raw files folded.
_FILE_ORDER = {
    ".md": 0,
    ".txt": 0,
    ".csv": 1,
    **dict.fromkeys(MEDIA_TYPES, 2),
    **dict.fromkeys((".json", ".toml"), 3),
}

Kind = Literal["run", "figure", "reproduce", "campaign", "tune", "files"]


def _subfolders(folder: Path) -> list[Path]:
    return sorted(
        p
        for p in folder.iterdir()
        if p.is_dir() and not p.is_symlink() and not p.name.startswith(".")
    )


def is_figure_folder(folder: Path) -> bool:
    """A ``robustarm reproduce`` figure folder: NOTES.md and the run folders behind it."""
    return (folder / "NOTES.md").is_file() and any(map(is_run_folder, _subfolders(folder)))


def figure_folders(out_dir: Path) -> list[Path]:
    """The figure folders in a reproduce output folder, in the seed's order."""
    order = {name: i for i, name in enumerate(FIGURES)}
    found = [p for p in _subfolders(out_dir) if is_figure_folder(p)]
    return sorted(found, key=lambda p: (order.get(p.name, len(order)), p.name))


def _reportable_files(folder: Path, depth: int = 0) -> bool:
    for path in folder.iterdir():
        if path.name.startswith("."):
            continue
        if (path.is_file() or path.is_symlink()) and path.suffix.lower() in REPORTABLE:
            return True  # a link is reported as not read, never followed
        if path.is_symlink():
            continue
        if path.is_dir() and depth < MAX_DEPTH and _reportable_files(path, depth + 1):
            return True
    return False


def folder_kind(folder: Path) -> Kind:
    """What kind of robustarm output ``folder`` is; ConfigError naming it if none."""
    if not folder.is_dir():
        raise ConfigError(f"{folder}: not a folder (expected a robustarm output folder)")
    if (folder / "config.toml").is_file() or (folder / "series.npz").is_file():
        return "run"  # an incomplete one is reported as such by run_section
    if is_figure_folder(folder):
        return "figure"
    if figure_folders(folder):
        return "reproduce"
    if (folder / CAMPAIGN_MANIFEST).is_file():
        return "campaign"
    if (folder / TUNING).is_file():
        return "tune"
    if _reportable_files(folder):
        return "files"
    raise ConfigError(
        f"{folder}: not a robustarm output (no run folder, figure folder, {CAMPAIGN_MANIFEST}, "
        "PNG, Markdown or CSV file in it)"
    )


# --- figure folders ----------------------------------------------------------------------------


def _notes_title(folder: Path) -> str:
    """The first Markdown heading of NOTES.md, or the folder's name."""
    lines = read_part(folder / "NOTES.md").splitlines()
    return next((line[2:].strip() for line in lines if line.startswith("# ")), folder.name)


def _figure_report(folder: Path) -> tuple[str, Markup]:
    spec = FIGURES.get(folder.name)
    title = spec.caption if spec is not None else _notes_title(folder)
    parts = [heading(1, title)]
    main = folder / f"{folder.name}.png"
    images = [main] if main.is_file() else sorted(folder.glob("*.png"))
    parts += [media(path, f"{path.name}: {title}") for path in images]
    notes = read_part(folder / "NOTES.md")
    # NOTES.md opens with the caption, which is the page's title already.
    body = "\n".join(notes.splitlines()[1:]) if notes.startswith("# ") else notes
    parts.append(markdown_to_html(body))
    comparison = folder / "comparison.md"
    if comparison.is_file():
        text = read_part(comparison)
        if text.strip() not in notes:
            parts += [heading(2, "Comparison"), markdown_to_html(text)]
    parts += [run_section(run, level=2) for run in _subfolders(folder) if is_run_folder(run)]
    return title, join(parts)


# --- campaign and other folders ----------------------------------------------------------------


def _campaign_header(folder: Path) -> tuple[str, list[Markup]]:
    try:
        manifest = json.loads(read_part(folder / CAMPAIGN_MANIFEST))
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{folder / CAMPAIGN_MANIFEST}: not valid JSON ({exc})") from None
    campaign = manifest.get("campaign") if isinstance(manifest, dict) else None
    name = campaign.get("name") if isinstance(campaign, dict) else None
    parts = []
    if isinstance(manifest, dict) and "fingerprint" in manifest:
        parts.append(paragraph(f"Campaign fingerprint {manifest['fingerprint']}.", cls="note"))
    source = folder / CAMPAIGN_SOURCE
    if source.is_file():
        text = read_part(source)
        parts.append(details(f"{CAMPAIGN_SOURCE} (the campaign file as given)", preformatted(text)))
    parquet = sorted(folder.rglob("*.parquet"))
    if parquet:
        rows = [(str(p.relative_to(folder)), f"{p.stat().st_size / 1024:.1f}") for p in parquet]
        listing = table(["Parquet file", "size [KiB]"], rows)
        parts.append(details(f"{len(parquet)} Parquet files (data for tools; not read)", listing))
    return f"Campaign {name or folder.name}", parts


def _tuning_header(folder: Path) -> tuple[str, list[Markup]]:
    try:
        data = json.loads(read_part(folder / TUNING))
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{folder / TUNING}: not valid JSON ({exc})") from None
    name = data.get("name") if isinstance(data, dict) else None
    parts = []
    study = folder / "study.sqlite"
    if study.is_file():
        note = f"The Optuna study: study.sqlite ({study.stat().st_size / 1024:.0f} KiB, not read)."
        parts.append(paragraph(note, cls="note"))
    return f"Tuning {name or folder.name}", parts


def _file_part(path: Path, level: int) -> Markup:
    suffix = path.suffix.lower()
    if suffix in MEDIA_TYPES:
        return media(path, path.name)  # which says a link is not embedded
    if path.is_symlink():
        return paragraph(f"{path.name}: not read — a symbolic link (a report reads only the "
                         "folder's own files)", cls="note")  # fmt: skip
    head = read_head(path, TEXT_SHOWN)
    if head is None:
        return paragraph(f"{path.name}: not read — not a regular file", cls="note")
    text, size = head
    shown = f"{path.name}: the first {TEXT_SHOWN // 2**20} MiB of {size / 2**20:.1f} MiB shown"
    cut = paragraph(shown, cls="note") if size > TEXT_SHOWN else Markup("")
    if suffix == ".md":
        return join([heading(level, path.name), markdown_to_html(text, shift=level), cut])
    if suffix == ".csv":
        if size > TEXT_SHOWN:  # the last line read may be cut short
            text = text[: text.rfind("\n") + 1]
        return join([heading(level, path.name), csv_table(text), cut])
    if suffix == ".txt":
        return join([heading(level, path.name), preformatted(text), cut])
    return join([details(path.name, preformatted(text)), cut])


def _files(folder: Path, level: int, depth: int, skip: set[str]) -> list[Markup]:
    """Every run folder, image, video, Markdown, CSV and text file under ``folder`` (files and
    folders named in ``skip`` left out)."""
    parts = []
    entries = sorted(p for p in folder.iterdir() if not p.name.startswith("."))
    files = [p for p in entries if (p.is_file() or p.is_symlink()) and p.name not in skip]
    for path in sorted(files, key=lambda p: (_FILE_ORDER.get(p.suffix.lower(), 9), p.name)):
        if path.suffix.lower() in _FILE_ORDER:
            parts.append(_file_part(path, level))
    for path in (p for p in entries if p.is_dir() and not p.is_symlink() and p.name not in skip):
        if is_run_folder(path):
            parts.append(run_section(path, level=level))
        elif depth < MAX_DEPTH:
            inner = _files(path, level + 1, depth + 1, skip)
            if inner:
                parts += [heading(level, f"{path.name}/"), *inner]
    return parts


def _folder_report(folder: Path, kind: Kind) -> tuple[str, Markup]:
    skip = {REPORT, INDEX, MARKER}
    if kind == "campaign":
        title, parts = _campaign_header(folder)
        skip |= {CAMPAIGN_SOURCE, CAMPAIGN_SUMMARY}
        # The summary (statistics and plots) is what a reader wants first; the raw tables after.
        summary = folder / CAMPAIGN_SUMMARY
        if summary.is_dir():
            parts += [heading(2, f"{CAMPAIGN_SUMMARY}/"), *_files(summary, 3, 1, skip)]
    elif kind == "tune":
        title, parts = _tuning_header(folder)
    else:
        title, parts = f"Folder {folder.name}", []
    parts = [heading(1, title), *parts, *_files(folder, 2, 0, skip)]
    return title, join(parts)


# --- entry points ------------------------------------------------------------------------------


def write_report(folder: str | Path, *, force: bool = False) -> Path:
    """Write ``folder/report.html`` and return its path; for a reproduce output folder, write
    each figure folder's report and the index, and return the index's path. A report.html that
    robustarm did not write is refused (ConfigError) unless ``force``."""
    folder = Path(folder)
    kind = folder_kind(folder)
    if kind == "reproduce":
        for figure in figure_folders(folder):
            write_report(figure, force=force)
        return write_index(folder, force=force)
    if kind == "run":
        title, body = f"Run {folder.name}", run_section(folder)
    elif kind == "figure":
        title, body = _figure_report(folder)
    else:
        title, body = _folder_report(folder, kind)
    return write_page(folder / REPORT, title, body, force=force)


def write_index(out_dir: str | Path, *, force: bool = False) -> Path:
    """Write ``out_dir/index.html``: every figure folder's image and caption, linking its report."""
    out_dir = Path(out_dir)
    figures = figure_folders(out_dir) if out_dir.is_dir() else []
    if not figures:
        raise ConfigError(f"{out_dir}: holds no figure folders made by robustarm reproduce")
    rows = []
    for folder in figures:
        spec = FIGURES.get(folder.name)
        caption = spec.caption if spec is not None else _notes_title(folder)
        target = REPORT if (folder / REPORT).is_file() else "NOTES.md"
        href = esc(f"{quote(folder.name)}/{target}")
        image = folder / f"{folder.name}.png"
        thumb = (
            Markup(f'<a href="{href}"><img src="{esc(data_uri(image))}" alt="{esc(caption)}"></a>')
            if image.is_file() and not image.is_symlink()
            else paragraph("(no figure image)", cls="note")
        )
        text = [
            Markup(f'<h2><a href="{href}">{esc(folder.name)}</a></h2>'),
            paragraph(caption),
        ]
        if spec is not None:
            text.append(paragraph(f"experiments: {', '.join(spec.experiments)}", cls="note"))
        rows.append(Markup(f'<div class="row">{thumb}<div>{join(text)}</div></div>'))
    body = join(
        [
            heading(1, "robustarm reproduce: the seed's figures"),
            paragraph(
                f"{len(figures)} figure folders in {out_dir.name}; each image links to the "
                "figure's report (its runs, parameters, metrics and plots).",
                cls="note",
            ),
            *rows,
        ]
    )
    return write_page(out_dir / INDEX, "robustarm reproduce", body, force=force)
