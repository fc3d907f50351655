"""HTML building blocks for self-contained reports: escaping, embedded images, tables, a page.

Files are data: every piece of text from a file goes through :func:`esc` (html.escape), and
only :class:`Markup` — HTML this module or :mod:`robustarm.output.report.markdown` built — is
inserted
as is. Images and videos are embedded as base64 data URIs; the page has no external CSS,
JavaScript, fonts or links, and its Content-Security-Policy forbids fetching anything.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from robustarm import resources
from robustarm.config import ConfigError
from robustarm.output.folders import GENERATOR, claim_file, record_file
from robustarm.resources import InputError, read_bytes

# SVG is left out on purpose: it can carry scripts and external references.
MEDIA_TYPES = {
    ".png": "image/png",
    ".gif": "image/gif",
    ".jpg": "image/jpeg",
    ".jpeg": "image/jpeg",
    ".mp4": "video/mp4",
}
IMAGE_SUFFIXES = (".png", ".gif", ".jpg", ".jpeg")
# Longer text files and tables are cut, with a note: a report is for reading.
MAX_TEXT_CHARS = 20_000
MAX_TABLE_ROWS = 200
OPEN_TABLE_ROWS = 20

CSP = "default-src 'none'; img-src data:; media-src data:; style-src 'unsafe-inline'"
CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #1a1a1a; background: #fff; line-height: 1.45; }
main { max-width: 1100px; margin: 0 auto; padding: 1.5rem 2rem 4rem; }
h1 { font-size: 1.6rem; border-bottom: 2px solid #0072B2; padding-bottom: .3rem; }
h2 { font-size: 1.3rem; margin-top: 2.2rem; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.1rem; margin-top: 1.6rem; }
table { border-collapse: collapse; margin: .6rem 0 1.2rem; font-size: .9rem; }
.scroll { overflow-x: auto; }
th, td { border: 1px solid #bbb; padding: .25rem .55rem; text-align: left;
         vertical-align: top; }
th { background: #eef3f8; }
td.num { text-align: right; font-variant-numeric: tabular-nums; font-family: monospace; }
tr.differs td { background: #fff3e0; }
figure { margin: 1rem 0 1.8rem; }
figure img, figure video { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: .9rem; color: #444; margin-top: .3rem; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: .6rem; overflow-x: auto;
      font-size: .82rem; }
code { background: #f1f1f1; padding: 0 .2rem; }
.note { color: #555; font-size: .9rem; }
.row { display: flex; gap: 1.4rem; align-items: flex-start; padding: 1rem 0;
       border-bottom: 1px solid #e4e4e4; }
.row img { width: 440px; max-width: 48vw; height: auto; border: 1px solid #ddd; }
.row h2 { margin-top: 0; border: none; }
"""


class Markup(str):
    """HTML that is safe to insert as is (built here, with every piece of text escaped)."""


def esc(text: object) -> Markup:
    """``text`` as HTML text; Markup passes through unchanged."""
    if isinstance(text, Markup):
        return text
    return Markup(html.escape(str(text), quote=True))


def join(parts: Iterable[str]) -> Markup:
    return Markup("\n".join(esc(part) for part in parts))


def tag(name: str, content: object, *, cls: str = "") -> Markup:
    attr = f' class="{esc(cls)}"' if cls else ""
    return Markup(f"<{name}{attr}>{esc(content)}</{name}>")


def paragraph(text: object, *, cls: str = "") -> Markup:
    return tag("p", text, cls=cls)


def heading(level: int, text: object) -> Markup:
    return tag(f"h{min(max(level, 1), 6)}", text)


def preformatted(text: str) -> Markup:
    if len(text) > MAX_TEXT_CHARS:
        text = text[:MAX_TEXT_CHARS] + f"\n… (cut at {MAX_TEXT_CHARS} characters)"
    return tag("pre", text)


def details(summary: object, content: object) -> Markup:
    return Markup(f"<details><summary>{esc(summary)}</summary>{esc(content)}</details>")


MEDIA_LIMIT = 64 * 2**20  # bytes of one embedded image or video


def read_head(path: Path, limit: int) -> tuple[str, int] | None:
    """The first ``limit`` bytes of the regular file ``path`` as text (UTF-8, undecodable bytes
    replaced) and its size; None for a symbolic link, a FIFO, a device or what cannot be read:
    a report of a folder someone sent reads nothing from elsewhere and never blocks."""
    try:
        data, size = resources.read_head(path, limit, what="report part")
    except InputError:
        return None
    return data.decode("utf-8", errors="replace"), size


def read_part(path: Path, limit: int = 16 * 2**20) -> str:
    """The text of a file robustarm wrote into the folder (its config, metrics, notes);
    ConfigError if it is a link, not a regular file, or larger than ``limit``."""
    head = read_head(path, limit + 1)
    if head is None:
        raise ConfigError(f"{path}: not read — a symbolic link or not a regular file")
    if head[1] > limit:
        raise ConfigError(f"{path}: {head[1] / 2**20:.0f} MiB, more than robustarm writes there")
    return head[0]


def data_uri(path: Path) -> str:
    """The file as a ``data:`` URI (base64); its type from the suffix.

    A symbolic link is refused: a report of a folder someone sent must not embed files from
    elsewhere on this machine; so is a file over :data:`MEDIA_LIMIT`.
    """
    if path.is_symlink():
        raise ConfigError(f"{path}: is a symbolic link; reports embed only the folder's own files")
    media = MEDIA_TYPES[path.suffix.lower()]
    data = read_bytes(path, what="the image", limit=MEDIA_LIMIT)
    return f"data:{media};base64,{base64.b64encode(data).decode('ascii')}"


def media(path: Path, caption: object) -> Markup:
    """An embedded image or video with a caption; a symbolic link is skipped with a note."""
    if path.is_symlink():
        return paragraph(
            f"{path.name}: not embedded — a symbolic link; reports embed only the folder's own "
            "files",
            cls="note",
        )
    if read_head(path, 0) is None or path.stat().st_size > MEDIA_LIMIT:
        return paragraph(f"{path.name}: not embedded — not a regular file, or over "
                         f"{MEDIA_LIMIT // 2**20} MiB", cls="note")  # fmt: skip
    src = esc(data_uri(path))
    if path.suffix.lower() == ".mp4":
        body = f'<video controls loop muted src="{src}"></video>'
    else:
        body = f'<img src="{src}" alt="{esc(caption)}">'
    return Markup(f"<figure>{body}<figcaption>{esc(caption)}</figcaption></figure>")


def _is_number(text: str) -> bool:
    try:
        float(text.replace("−", "-"))
    except ValueError:
        return False
    return True


def _cell(name: str, value: object) -> str:
    cls = ' class="num"' if not isinstance(value, Markup) and _is_number(str(value)) else ""
    return f"<{name}{cls}>{esc(value)}</{name}>"


def table(
    header: Sequence[object] | None,
    rows: Iterable[Sequence[object]],
    *,
    highlight: Iterable[bool] = (),
) -> Markup:
    """A table (no header row for None); cells are escaped unless Markup, numbers
    right-aligned; ``highlight`` marks rows (e.g. parameters where plant and model differ)."""
    marks = list(highlight)
    lines = ["<table>"]
    if header is not None:
        lines.append("<thead><tr>" + "".join(_cell("th", h) for h in header) + "</tr></thead>")
    lines.append("<tbody>")
    for i, row in enumerate(rows):
        cls = ' class="differs"' if i < len(marks) and marks[i] else ""
        lines.append(f"<tr{cls}>" + "".join(_cell("td", c) for c in row) + "</tr>")
    lines += ["</tbody>", "</table>"]
    # Wide tables scroll inside their box instead of widening the page.
    return Markup('<div class="scroll">' + "\n".join(lines) + "</div>")


def csv_table(text: str) -> Markup:
    """A CSV file (first row: the header) as a table, cut at :data:`MAX_TABLE_ROWS` rows."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return paragraph("(empty table)", cls="note")
    header, body = rows[0], rows[1:]
    out = table(header, body[:MAX_TABLE_ROWS])
    if len(body) > MAX_TABLE_ROWS:
        out = join([out, paragraph(f"… first {MAX_TABLE_ROWS} of {len(body)} rows", cls="note")])
    if len(body) > OPEN_TABLE_ROWS:  # a long table (e.g. one row per run) starts folded
        out = details(f"{len(body)} rows × {len(header)} columns", out)
    return out


def page(title: str, body: object) -> str:
    """A whole HTML document."""
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f'<meta name="generator" content="{GENERATOR}">\n'
        f"<title>{esc(title)}</title>\n<style>{CSS}</style>\n</head>\n"
        f"<body>\n<main>\n{esc(body)}\n</main>\n</body>\n</html>\n"
    )


def write_page(path: Path, title: str, body: object, *, force: bool = False) -> Path:
    """Write the page, complete or not at all (a temporary file renamed into place); refuse to
    overwrite a file robustarm did not write unless ``force``."""
    claim_file(path, force=force)
    partial = path.with_name(f".{path.name}.partial")
    try:
        partial.write_text(page(title, body), encoding="utf-8")
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    record_file(path)
    return path
