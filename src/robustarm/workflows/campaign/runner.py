"""``run_campaign``: chunk the runs, execute them, store each chunk as it finishes, report.

The recipe: open the folder (refusing another campaign's), skip the runs already stored, split
the rest into chunks, run them on the executor with a progress bar, write a part per finished
chunk, then assemble the table. A chunk that fails every attempt is reported in the outcome
and in failures.json; the other chunks' results stand, and ``resume=True`` retries it.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from robustarm.output.progress import bar
from robustarm.workflows.campaign import storage
from robustarm.workflows.campaign.executors import Executor, LocalExecutor
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.worker import Chunk, Row, compile_loops, run_chunk

RETRIES = 2  # more attempts for a chunk that raised or lost its worker


@dataclass(frozen=True)
class ChunkFailure:
    """A chunk that failed every attempt: its runs, the attempts made and the last error."""

    runs: Chunk
    attempts: int
    error: str


@dataclass(frozen=True)
class CampaignOutcome:
    """What a campaign call achieved. n_done counts stored runs, earlier calls' included."""

    folder: Path
    n_runs: int
    n_done: int
    failures: tuple[ChunkFailure, ...]
    table: Path

    @property
    def complete(self) -> bool:
        return self.n_done == self.n_runs


def chunks_of(n_runs: int, done: set[int], size: int) -> Iterator[Chunk]:
    """Consecutive ``size``-run chunks of the runs 0 .. n_runs − 1 not in ``done``, made as
    they are asked for: a campaign of a billion runs starts at once, in constant memory."""
    chunk: list[int] = []
    for run in range(n_runs):
        if run in done:
            continue
        chunk.append(run)
        if len(chunk) == size:
            yield tuple(chunk)
            chunk = []
    if chunk:
        yield tuple(chunk)


def run_campaign(
    campaign: Campaign,
    out_dir: Path,
    *,
    executor: Executor | None = None,
    resume: bool = False,
    progress: bool = True,
    retries: int = RETRIES,
    csv: bool = False,
) -> CampaignOutcome:
    """Run every run of ``campaign`` not yet stored in ``out_dir``; see the module docstring.

    executor : default :class:`LocalExecutor` (every local core); progress : a tqdm bar of runs
    done with an ETA (on terminals); retries : more attempts for a failing chunk; csv : also
    write results.csv. Local workers are fresh processes (forked from a fork server, or
    spawned) that import the caller's main module, so a script must call this under
    ``if __name__ == "__main__":``.
    """
    out_dir = Path(out_dir)
    executor = executor or LocalExecutor()
    executor.check()  # an unreachable cluster is refused before the folder is made
    done = storage.prepare(out_dir, campaign, resume=resume)
    failures: list[ChunkFailure] = []
    with bar(
        total=campaign.n_runs,
        initial=len(done),
        desc=campaign.name,
        unit="run",
        enabled=progress,
        smoothing=0.1,
    ) as runs_bar:

        def on_done(chunk: Chunk, rows: list[Row]) -> None:
            if sorted(int(row["run"]) for row in rows) != sorted(chunk):
                raise RuntimeError(f"chunk {chunk[0]}..{chunk[-1]}: rows for other runs")
            storage.write_part(out_dir, rows)
            runs_bar.update(len(rows))

        def on_failed(chunk: Chunk, attempts: int, error: str) -> None:
            failures.append(ChunkFailure(chunk, attempts, error))
            first_line = error.splitlines()[0] if error else "?"
            runs_bar.write(
                f"chunk of runs {chunk[0]}..{chunk[-1]} failed {attempts}×: {first_line}",
                file=sys.stderr,
            )

        if len(done) < campaign.n_runs:
            if getattr(executor, "same_machine", False):
                runs_bar.set_postfix_str("compiling")
                # A run that fails here fails again in its chunk, where it is reported.
                with contextlib.suppress(Exception):
                    compile_loops(campaign)
                runs_bar.set_postfix_str("")
            executor.run(
                run_chunk,
                campaign,
                chunks_of(campaign.n_runs, done, campaign.chunk_size),
                retries=retries,
                on_done=on_done,
                on_failed=on_failed,
            )
    table = storage.assemble(out_dir, campaign)
    paths = storage.write_results(out_dir, table, csv=csv)
    failures.sort(key=lambda f: f.runs)
    storage.write_failures(
        out_dir,
        [{"runs": list(f.runs), "attempts": f.attempts, "error": f.error} for f in failures],
    )
    return CampaignOutcome(
        folder=out_dir,
        n_runs=campaign.n_runs,
        n_done=table.num_rows,
        failures=tuple(failures),
        table=paths[0],
    )
