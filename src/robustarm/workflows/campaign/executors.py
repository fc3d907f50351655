"""Where chunks run: all local cores (a process pool) or a Dask cluster, with retries.

Both executors call ``task(campaign, chunk)`` for every chunk and report each chunk once:
``on_done(chunk, rows)`` or, after ``retries`` more attempts, ``on_failed(chunk, attempts,
error)``. Results come back to this process, which stores them, so workers need no shared
file system.
"""

from __future__ import annotations

import multiprocessing
import os
import re
import socket
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

from robustarm.config import ConfigError
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.worker import Chunk, Row

Task = Callable[[Campaign, Chunk], list[Row]]
# A Dask scheduler's address: protocol://host:port (host a name, IPv4, or [IPv6]).
ADDRESS = re.compile(
    r"(?P<protocol>tcp|tls|ucx)://(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(?P<port>\d{1,5})"
)

# Workers that die before finishing anything are not a chunk's fault: usually a script that
# starts a campaign without the main guard, which every worker re-runs (it imports the script).
START_UP_DEATHS = (
    "the worker processes died 3 times before finishing any chunk. A script that runs a "
    'campaign must do so under `if __name__ == "__main__":` (every worker imports '
    "the script); otherwise see the workers' errors above (out of memory?)"
)
OnDone = Callable[[Chunk, list[Row]], None]
OnFailed = Callable[[Chunk, int, str], None]


class Executor(Protocol):
    """Runs chunks somewhere; see the module docstring. ``check()`` raises ConfigError where
    the chunks could not run (an unreachable cluster), before anything is created."""

    # An executor whose workers read this machine's compiled-code cache says so with a
    # ``same_machine = True`` class attribute: the campaign then compiles once, first.

    def check(self) -> None: ...

    def run(
        self,
        task: Task,
        campaign: Campaign,
        chunks: Iterable[Chunk],
        *,
        retries: int,
        on_done: OnDone,
        on_failed: OnFailed,
    ) -> None: ...


def describe_error(exc: BaseException) -> str:
    """The exception and, for one raised in a worker, the worker's traceback."""
    text = "".join(traceback.format_exception_only(exc)).strip()
    remote = exc.__cause__  # concurrent.futures attaches the worker's traceback here
    if remote is not None:
        text += "\n" + str(remote).strip()
    return text


CHECK_TIMEOUT = 10.0  # [s] for the connection check before a campaign starts
HANDSHAKE_TIMEOUT = 5.0  # [s] for a scheduler's first bytes (it speaks first, at once)
MAX_HANDSHAKE = 2**26  # bytes: a scheduler's handshake message is a few hundred
PARENT_POLL = 0.5  # [s] how often a worker checks that the campaign that started it is alive


def watch_parent(parent: int) -> None:
    """In a worker: exit as soon as ``parent`` (the campaign's process) is gone.

    A pool's workers outlive a parent killed with SIGKILL (nothing tells them), holding memory
    and a CPU each; a daemon thread that sees ``parent`` gone, or the worker re-parented (its
    fork server exits with the campaign's process), ends it.
    """
    started_under = os.getppid()  # the campaign's process, or the fork server

    def alive() -> bool:
        try:
            os.kill(parent, 0)
        except ProcessLookupError:
            return False
        except PermissionError:  # there, under another user: not ours, but not gone
            return True
        return True

    def watch() -> None:
        while os.getppid() == started_under and alive():
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="robustarm-watch-parent", daemon=True).start()


def start_worker(parent: int, environment: dict[str, str]) -> None:
    """A worker's first act: the campaign process's environment as it is now (a worker forked
    from the fork server would have the server's, from when it started), then the watch."""
    os.environ.clear()
    os.environ.update(environment)
    watch_parent(parent)


# What a chunk needs, imported once by the fork server so that every worker forked from it
# starts with them loaded (a spawned worker imports them itself: ~1 s of CPU each).
PRELOAD = ["robustarm.workflows.campaign.worker", "robustarm.fast.batch", "robustarm.fast.loop"]


def worker_context() -> multiprocessing.context.BaseContext:
    """How local workers start: forked from a fork server where the platform has one (a fresh,
    single-threaded process that imported :data:`PRELOAD`; one per campaign process, reused
    by every pool it starts), else spawned. Both import the caller's main module afresh."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(PRELOAD)
        return context
    return multiprocessing.get_context("spawn")


@dataclass(frozen=True)
class LocalExecutor:
    """A pool of ``workers`` processes on this machine (default: every core).

    Processes are forked from a fork server (:func:`worker_context`), never from the
    campaign's process: forking a parent that holds threads (tqdm's monitor, a BLAS pool) can
    deadlock a child. A worker that dies breaks the pool; it is replaced and
    the chunks that were running are retried, each charged one attempt (which of them killed
    the worker cannot be known).
    """

    workers: int | None = None
    same_machine: ClassVar[bool] = True

    def __post_init__(self) -> None:
        if self.workers is not None and self.workers < 1:
            raise ConfigError(f"--workers {self.workers}: expected at least 1")

    def check(self) -> None:
        """Nothing to check: this machine is there."""

    @property
    def n_workers(self) -> int:
        return self.workers or os.cpu_count() or 1

    def _pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            self.n_workers,
            mp_context=worker_context(),
            initializer=start_worker,
            initargs=(os.getpid(), dict(os.environ)),
        )

    def run(
        self,
        task: Task,
        campaign: Campaign,
        chunks: Iterable[Chunk],
        *,
        retries: int,
        on_done: OnDone,
        on_failed: OnFailed,
    ) -> None:
        fresh = iter(chunks)  # made as they are taken: a huge campaign is never listed
        pending: deque[Chunk] = deque()  # chunks to retry, before any fresh one
        attempts: dict[Chunk, int] = {}
        running: dict[Future[list[Row]], Chunk] = {}
        pool = self._pool()
        breaks = finished = 0

        def retry_or_fail(chunk: Chunk, error: str) -> None:
            attempts[chunk] = attempts.get(chunk, 0) + 1
            if attempts[chunk] > retries:
                on_failed(chunk, attempts.pop(chunk), error)
            else:
                pending.appendleft(chunk)

        def take() -> Chunk | None:
            return pending.popleft() if pending else next(fresh, None)

        try:
            chunk_or_none = take()
            while chunk_or_none is not None or running:
                # A bounded queue keeps memory flat for huge campaigns and lets a broken pool
                # lose only the chunks that were actually in it.
                while chunk_or_none is not None and len(running) < 2 * self.n_workers:
                    running[pool.submit(task, campaign, chunk_or_none)] = chunk_or_none
                    chunk_or_none = take()
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                broken = False
                for future in done:
                    chunk = running.pop(future)
                    try:
                        rows = future.result()
                    except BrokenProcessPool as exc:
                        broken = True
                        retry_or_fail(chunk, f"a worker process died ({exc})")
                    except Exception as exc:
                        finished += 1
                        retry_or_fail(chunk, describe_error(exc))
                    else:
                        finished += 1
                        attempts.pop(chunk, None)
                        on_done(chunk, rows)
                if broken:
                    breaks += 1
                    if breaks >= 3 and not finished:
                        raise RuntimeError(START_UP_DEATHS)
                    for future, chunk in list(running.items()):
                        future.cancel()
                        retry_or_fail(chunk, "a worker process died")
                    running.clear()
                    pool.shutdown(wait=False, cancel_futures=True)
                    pool = self._pool()
                if chunk_or_none is None:  # a retry may have come back after the last chunk
                    chunk_or_none = take()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


@dataclass(frozen=True)
class DaskExecutor:
    """A Dask cluster at ``address`` (e.g. ``tcp://10.0.0.5:8786``; a dask-jobqueue SLURM
    cluster's ``scheduler_address``).

    Dask retries a chunk that raised (``retries=``) and reschedules the chunk of a worker that
    died; a chunk whose workers keep dying fails with ``KilledWorker``. Workers need robustarm
    installed (the same version).
    """

    address: str
    timeout: float = 30.0  # [s] to connect to the scheduler
    same_machine: ClassVar[bool] = False  # its workers compile for their own machines

    def __post_init__(self) -> None:
        match = ADDRESS.fullmatch(self.address.strip()) if isinstance(self.address, str) else None
        if match is None or not 0 < int(match.group("port")) < 65536:
            shown = repr(self.address)[:80]
            raise ConfigError(
                f"--cluster {shown}: expected a scheduler address PROTOCOL://HOST:PORT, e.g. "
                "tcp://10.0.0.5:8786 (protocols: tcp, tls, ucx)"
            )

    def _client(self, timeout: float | None = None) -> Any:
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError('--cluster needs Dask: pip install "dask[distributed]"') from None
        try:
            return Client(self.address, timeout=f"{timeout or self.timeout}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise self._cannot_connect(exc) from None

    def _cannot_connect(self, exc: Exception) -> ConfigError:
        return ConfigError(f"--cluster {self.address}: cannot connect ({exc})")

    def check(self) -> None:
        """Connect once and close: a campaign checks its cluster before it creates anything
        (a scheduler that is up answers at once; Dask retries a refused connection until the
        timeout, so the check waits 10 s at most)."""
        self._probe()
        self._client(min(self.timeout, CHECK_TIMEOUT)).close()

    def _probe(self) -> None:
        """Look at the address before Dask does. Where nothing listens, the host refuses at
        once: say so then, rather than after Dask's retries. Where something listens, a Dask
        scheduler speaks first, a message whose first 8 bytes are its (small) length: a
        service that says nothing (Dask would wait forever) or something else (an HTTP
        server's 'HTTP/1.1' read as a length asked for 3 EiB) is refused before Dask reads
        it. Unresolved or unreachable hosts, and tls/ucx, are left to Dask."""
        match = ADDRESS.fullmatch(self.address.strip())
        if match is None or match.group("protocol") != "tcp":
            return
        host, port = match.group("host").strip("[]"), int(match.group("port"))
        try:
            connection = socket.create_connection(
                (host, port), timeout=min(self.timeout, CHECK_TIMEOUT)
            )
        except ConnectionRefusedError as exc:
            raise self._cannot_connect(exc) from None
        except OSError:
            return  # unresolved, unreachable or slow: Dask's connection says what it finds
        with connection:
            connection.settimeout(HANDSHAKE_TIMEOUT)
            head = b""
            try:
                while len(head) < 8:
                    more = connection.recv(8 - len(head))
                    if not more:
                        break
                    head += more
            except OSError:  # socket.timeout among them
                pass
        if len(head) < 8:
            raise ConfigError(
                f"--cluster {self.address}: something listens there but sent no Dask handshake "
                f"within {HANDSHAKE_TIMEOUT:g} s; is it a Dask scheduler's address?"
            )
        if int.from_bytes(head, "little") > MAX_HANDSHAKE:
            raise ConfigError(
                f"--cluster {self.address}: answered {head!r}, not as a Dask scheduler does; "
                "is it a Dask scheduler's address (not its dashboard's)?"
            )

    def run(
        self,
        task: Task,
        campaign: Campaign,
        chunks: Iterable[Chunk],
        *,
        retries: int,
        on_done: OnDone,
        on_failed: OnFailed,
    ) -> None:
        from distributed import as_completed

        with self._client() as client:
            # Sent once, not once per chunk.
            shared = client.scatter(campaign, broadcast=True)
            # A window of futures, not one per chunk: a huge campaign is never listed.
            window = max(4, 2 * sum(client.nthreads().values()))
            fresh = iter(chunks)
            futures: dict[Any, Chunk] = {}

            def submit() -> bool:
                chunk = next(fresh, None)
                if chunk is None:
                    return False
                future = client.submit(task, shared, chunk, retries=retries, pure=False)
                futures[future] = chunk
                completed.add(future)
                return True

            completed = as_completed()
            while len(futures) < window and submit():
                pass
            for future in completed:
                chunk = futures.pop(future)
                if future.status == "error":
                    on_failed(chunk, retries + 1, describe_error(future.exception()))
                else:
                    on_done(chunk, future.result())
                future.release()
                submit()
