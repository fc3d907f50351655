"""The little Markdown robustarm writes (NOTES.md, comparison.md), rendered to HTML.

Headings, paragraphs, ``-`` lists, fenced code blocks, pipe tables (with ``\\|`` for a literal
bar), inline ``code`` and ``**bold**``. No raw HTML and no links: all text is escaped, so a
Markdown file can never add markup, scripts or network references to a report.
"""

from __future__ import annotations

import re

from robustarm.output.report.html import Markup, esc, heading, join, paragraph, table, tag

_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*(.+?)\*\*")
_BACKSLASH = re.compile(r"\\([\\`*_{}\[\]()#+\-.!|])")
_CELL_BAR = re.compile(r"(?<!\\)\|")
_RULE_CELL = re.compile(r"^\s*:?-+:?\s*$")
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def inline(text: str) -> Markup:
    """One line of text: code spans kept literal, **bold**, backslash escapes."""
    out = []
    for i, part in enumerate(_CODE.split(text)):
        if i % 2:  # inside backticks: literal text
            out.append(f"<code>{esc(part)}</code>")
        else:
            escaped = esc(_BACKSLASH.sub(r"\1", part))
            out.append(_BOLD.sub(r"<strong>\1</strong>", escaped))
    return Markup("".join(out))


def _cells(line: str) -> list[str]:
    line = line.strip()
    line = line[1:] if line.startswith("|") else line
    line = line[:-1] if line.endswith("|") and not line.endswith("\\|") else line
    return [cell.strip() for cell in _CELL_BAR.split(line)]


def markdown_table(lines: list[str]) -> Markup:
    """Pipe-table lines (header, rule, rows) as an HTML table."""
    rows = [_cells(line) for line in lines]
    has_rule = len(rows) > 1 and all(_RULE_CELL.match(c) for c in rows[1])
    header, body = (rows[0], rows[2:]) if has_rule else (None, rows)
    cells = [[inline(c) for c in row] for row in body]
    return table(None if header is None else [inline(c) for c in header], cells)


def _blocks(text: str) -> list[tuple[str, list[str]]]:
    """Split into (kind, lines) blocks: heading, code, table, list, paragraph."""
    blocks: list[tuple[str, list[str]]] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if not stripped:
            i += 1
        elif stripped.startswith("```"):
            end = next((j for j in range(i + 1, len(lines)) if lines[j].strip() == "```"), None)
            stop = len(lines) if end is None else end
            blocks.append(("code", lines[i + 1 : stop]))
            i = stop + 1
        elif _HEADING.match(stripped):
            blocks.append(("heading", [stripped]))
            i += 1
        else:
            kind = _kind(stripped)
            group = []
            while i < len(lines) and lines[i].strip() and _kind(lines[i].strip()) == kind:
                group.append(lines[i])
                i += 1
            blocks.append((kind, group))
    return blocks


def _kind(stripped: str) -> str:
    if stripped.startswith("```") or _HEADING.match(stripped):
        return "other"
    if stripped.startswith("|"):
        return "table"
    if stripped.startswith(("- ", "* ")):
        return "list"
    return "paragraph"


def markdown_to_html(text: str, *, shift: int = 0) -> Markup:
    """Render Markdown; headings move down by ``shift`` levels (to nest inside a page)."""
    out = []
    for kind, lines in _blocks(text):
        if kind == "heading":
            match = _HEADING.match(lines[0])
            assert match is not None  # _blocks made it a heading because it matched
            out.append(heading(len(match.group(1)) + shift, inline(match.group(2))))
        elif kind == "code":
            out.append(tag("pre", "\n".join(lines)))
        elif kind == "table":
            out.append(markdown_table(lines))
        elif kind == "list":
            items = "".join(f"<li>{inline(line.strip()[2:])}</li>" for line in lines)
            out.append(Markup(f"<ul>{items}</ul>"))
        else:
            out.append(paragraph(inline(" ".join(line.strip() for line in lines))))
    return join(out)
