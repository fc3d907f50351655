"""A fixed layout for the plots of a run, in points, set once before the only draw.

matplotlib's constrained layout draws every figure twice on save (once to measure every text's
extent, once to render) and its ``wrap=True`` measures the footnote again for each word it tries
on a line: that text layout was most of the seconds ``robustarm run`` spent on its five PNGs.
These figures have a known shape (one or two stacked panels, a title, a footnote of parameters),
so the margins follow from font sizes and line counts, and the only measured quantity, the width
of the widest y tick label, is estimated from its characters (DejaVu Sans digits are 0.64 em).
"""

from __future__ import annotations

import re
import textwrap
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure

NOTE_SIZE = 7.0  # pt, the footnote of parameters
TEXT_SIZE = 10.0  # pt, tick and axis labels (the style's font.size)
TITLE_SIZE = 12.0  # pt, a panel's title (matplotlib's "large" at font.size 10)
LINE = 1.2  # matplotlib's line spacing, in font sizes
DIGIT = 0.64  # em, the width of a DejaVu Sans digit, the widest character of a tick label
PAD = 6.0  # pt, around the figure's edge
TICK = 7.0  # pt, a tick's length and its label's pad (3.5 each)
LABEL_BAND = TEXT_SIZE * LINE + 4.0  # pt, an axis label and its pad
X_BAND = TICK + TEXT_SIZE * LINE + LABEL_BAND  # pt, below a panel: tick labels and the x label
# The footnote's characters per point of width: DejaVu Sans averages about 0.52 em a character
# in these notes; 0.6 em leaves a margin for wider ones.
NOTE_CHAR = 0.6 * NOTE_SIZE


def add_footnote(fig: Figure, notes: str) -> int:
    """Write ``notes`` at the figure's bottom left, broken into lines that fit its width (a
    character count, not matplotlib's ``wrap=True``); the number of lines."""
    if not notes:
        return 0
    width, height = fig.get_size_inches()
    text = textwrap.fill(
        notes, width=int((72 * width - 2 * PAD) / NOTE_CHAR), break_on_hyphens=False
    )
    fig.text(
        PAD / 72 / width, PAD / 72 / height, text, fontsize=NOTE_SIZE, va="bottom", color="0.25"
    )
    return text.count("\n") + 1


def _ytick_chars(ax: Axes) -> int:
    """Characters in the widest y tick label the draw will show (mathtext markup not counted)."""
    low, high = sorted(ax.get_ylim())  # autoscales now, as the draw would
    locs = [v for v in ax.yaxis.get_major_locator()() if low <= v <= high]
    labels = ax.yaxis.get_major_formatter().format_ticks(locs)
    return max((len(re.sub(r"\\mathdefault|[${}^\\]", "", s)) for s in labels), default=1)


def _fit_ylabel(ax: Axes, room: float) -> int:
    """Break the y label before its unit where it is longer than ``room`` points (a panel's
    height); the label's number of lines."""
    label = ax.get_ylabel()
    if len(label) * 0.6 * TEXT_SIZE > room and " [" in label:
        ax.set_ylabel(label.replace(" [", "\n[", 1))
    return ax.get_ylabel().count("\n") + 1


def fix_layout(
    fig: Figure, axes: Sequence[Axes], *, title: bool, note_lines: int, shared_x: bool = False
) -> None:
    """Place the stacked ``axes`` (the first with an 11 pt title when ``title``, the others
    with a panel title each, or, ``shared_x``, none and x tick labels under the last only)
    above ``note_lines`` lines of footnote."""
    width, height = (72 * s for s in fig.get_size_inches())
    right = PAD + TEXT_SIZE  # the last x tick label reaches past the axes by half its width
    top = PAD + (11.0 * LINE + 6.0 if title else TEXT_SIZE / 2)  # the title, or half a y label
    notes = note_lines * NOTE_SIZE * LINE + (4.0 if note_lines else 0.0)
    bottom = PAD + X_BAND + notes
    # between panels: one's x band and the next's title, or a margin where they share x
    gap = 2 * PAD if shared_x else X_BAND + TITLE_SIZE * LINE + 6.0 + PAD
    panel = (height - top - bottom - gap * (len(axes) - 1)) / len(axes)
    lines = max(_fit_ylabel(ax, panel) for ax in axes)
    chars = max(_ytick_chars(ax) for ax in axes)
    left = PAD + LABEL_BAND + (lines - 1) * TEXT_SIZE * LINE + chars * DIGIT * TEXT_SIZE + TICK
    fig.subplots_adjust(
        left=left / width,
        right=1 - right / width,
        top=1 - top / height,
        bottom=bottom / height,
        hspace=gap / panel,  # in units of the mean panel height
    )
