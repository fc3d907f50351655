"""Progress on long work (tqdm), on stderr: a live bar on a terminal; elsewhere (a log file, CI, a
pipe) a plain line every :data:`LOG_INTERVAL` seconds once the work has taken that long, and a
last line when it ends, so a log shows that a long command is alive and how far it got."""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:  # imported where a bar is made (43 ms: not for a run that is done before)
    from tqdm import tqdm

LOG_INTERVAL = 10.0  # s: between progress lines where stderr is not a terminal
SHORT = 0.5  # s: work done sooner gets no bar of simulated samples at all


class _Lines:
    """tqdm's redraws ('\\r' + the bar) as whole lines, for a stream that is not a terminal."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.last = ""

    def write(self, text: str) -> None:
        line = text.replace("\r", "").strip()
        if line and line != self.last:
            self.stream.write(line + "\n")
            self.last = line

    def flush(self) -> None:
        self.stream.flush()


def bar(*, total: int, desc: str, unit: str, enabled: bool = True, **options: Any) -> tqdm:
    """A tqdm bar over ``total`` items on stderr (see the module's text); none if not enabled.

    options : further tqdm arguments (initial, smoothing, ...)."""
    from tqdm import tqdm

    stream = sys.stderr
    if not enabled:
        return tqdm(total=total, desc=desc, unit=unit, disable=True, **options)
    if stream.isatty():
        return tqdm(total=total, desc=desc, unit=unit, file=stream, leave=False, **options)
    return tqdm(
        total=total,
        desc=desc,
        unit=unit,
        file=_Lines(stream),
        delay=LOG_INTERVAL,
        mininterval=LOG_INTERVAL,
        ascii=True,
        ncols=100,
        leave=True,
        **options,
    )


@contextlib.contextmanager
def progress_bar(label: str) -> Iterator[Callable[[int, int], None]]:
    """A :func:`bar` over simulated samples, as a progress callback ``(done, total)``, made at
    the first report after :data:`SHORT` seconds: a compiled run, which reports only once it
    has ended (in milliseconds), gets none — what a bar would have shown of it is nothing (on a
    terminal it is cleared at the end, in a log it waits :data:`LOG_INTERVAL`)."""
    start = time.monotonic()
    made: list[tqdm] = []

    def update(done: int, total: int) -> None:
        if not made:
            if time.monotonic() - start < SHORT:
                return
            made.append(bar(total=total, desc=label, unit="sample", unit_scale=True))
        made[0].total = total
        made[0].update(done - made[0].n)

    try:
        yield update
    finally:
        for samples in made:
            samples.close()
