"""Single compiled runs write into spare memory only once no array of an earlier Result uses it."""

from __future__ import annotations

import gc
import threading
import weakref

import numpy as np

from robustarm import ComputedTorque, Plant, TwoLinkArm, seed_reference, simulate
from robustarm.fast import buffers

PLANT = Plant(TwoLinkArm())


def run(kp: float, t_final: float = 1.0):
    law = ComputedTorque(TwoLinkArm().replace(a1=0.5), [kp, kp], [15.0, 15.0])
    return simulate(PLANT, law, seed_reference(), t_final=t_final, engine="compiled")


def test_a_result_that_is_kept_is_never_written_over() -> None:
    first = run(49.0)
    copy = {name: np.array(getattr(first, name)) for name in ("t", "q", "dq", "tau")}
    signals = {name: np.array(v) for name, v in first.signals.items()}
    for kp in (10.0, 100.0, 400.0):  # other runs, each of which could take a spare block
        assert not np.array_equal(run(kp).q, copy["q"])
    for name, values in copy.items():
        np.testing.assert_array_equal(getattr(first, name), values)
    for name, values in signals.items():
        np.testing.assert_array_equal(first.signals[name], values)


def test_an_array_taken_from_a_result_keeps_its_memory() -> None:
    q = run(49.0).q  # the Result itself is gone, its q is not
    kept = q.copy()
    for kp in (10.0, 100.0, 400.0):
        run(kp)
    np.testing.assert_array_equal(q, kept)


def test_the_memory_of_a_dropped_result_serves_the_next_run() -> None:
    first = run(49.0)
    assert first.q.base is not None  # a view of the run's block
    block = weakref.ref(first.q.base)
    expected = run(100.0).q.copy()
    del first
    gc.collect()
    again = run(100.0)
    assert again.q.base is block()  # the same memory, used again
    np.testing.assert_array_equal(again.q, expected)  # and the run is the same run


def test_threads_never_share_a_block() -> None:
    """Runs in threads at once: each Result equals the same run made alone."""
    gains = [10.0, 49.0, 100.0, 400.0] * 3
    alone = {kp: run(kp).q.copy() for kp in set(gains)}
    got: dict[int, np.ndarray] = {}

    def work(i: int) -> None:
        got[i] = run(gains[i]).q.copy()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(gains))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for i, kp in enumerate(gains):
        np.testing.assert_array_equal(got[i], alone[kp])


def test_no_block_larger_than_the_bound_is_kept() -> None:
    big, small = np.empty(buffers.SPARE_BYTES // 8 + 1), np.empty(1000)
    refs = weakref.ref(big), weakref.ref(small)
    buffers.keep(big)
    buffers.keep(small)
    del big, small
    gc.collect()
    assert refs[0]() is None  # its memory went back
    assert refs[1]() is not None  # the pool holds this one


def test_a_short_run_does_not_take_a_long_runs_block() -> None:
    """A kept short Result holds a block of its own size, not a dropped long run's."""
    long = run(49.0, t_final=10.0)
    block = weakref.ref(long.q.base)
    del long
    gc.collect()
    short = run(49.0, t_final=0.01)
    assert short.q.base is not block()
    assert short.q.base.nbytes <= buffers.SLACK * short.q.base.size * 8
    again = run(49.0, t_final=10.0)  # and the long block still serves a long run
    assert again.q.base is block()


def test_memory_robustarm_did_not_allocate_is_never_used() -> None:
    users = bytearray(8 * 1000)
    buffers.keep(np.frombuffer(users)[10:])  # a view of a user's buffer, whose base is not ours
    buffers.keep(np.frombuffer(users))
    for size in (500, 990, 1000):
        buffers.block(size)[:] = 7.0
    assert not any(users)
