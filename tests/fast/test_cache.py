"""The compiled loops are found in numba's disk cache by a fresh process.

numba keys a cached closure by its cells' pickled contents; a loop that closed over a dispatcher
(which pickles with a fresh id in every process) was compiled again by every process — every
campaign worker recompiled its batch loop, 15–40 s each.
"""

from __future__ import annotations

import pickle
import subprocess
import sys

import pytest

RUN = """
import numpy as np
from robustarm import (
    AdaptiveRho, Plant, RobustInverseDynamics, TwoLinkArm, seed_reference, simulate
)
from robustarm.fast import simulate_batch
from robustarm.fast.loops import batch_loop, single_loop
from robustarm.fast.packing import prepare
arm = TwoLinkArm()
c = RobustInverseDynamics(arm.replace(a1=0.5, a2=0.7), [49, 68], [15, 28], AdaptiveRho(1000))
theta = np.tile(arm.theta, (2, 1))
simulate_batch(Plant(arm), c, seed_reference(), t_final=0.01, plant_params=theta)
simulate(Plant(arm), c, seed_reference(), t_final=0.01)
plant, ctrl = prepare(Plant(arm), c)
key = (ctrl.kind, ctrl.model.family, plant.family)
single = single_loop(*key)
print(*(sum(f.stats.cache_misses.values()) for f in (batch_loop(*key), single)))
print(len(single.signatures))
"""


def _run() -> list[int]:
    done = subprocess.run([sys.executable, "-c", RUN], capture_output=True, text=True, check=True)
    return [int(x) for x in done.stdout.split()]


def test_a_fresh_process_loads_the_batch_and_single_loops_from_the_cache() -> None:
    _run()  # compiles (or loads) and writes the cache
    misses_batch, misses_single, signatures = _run()
    assert (misses_batch, misses_single) == (0, 0)
    # A single run and a batch share one compiled single loop (a literal argument in the
    # batch's call once made a second signature, compiled again).
    assert signatures == 1


TINY = """
import numba

@numba.njit(cache=True)
def plus_one(x):
    return x + 1
"""

CALL = """
import sys
sys.path.insert(0, {folder!r})
from tiny_loop import plus_one
from robustarm.fast.compiled import guard_disk_cache
guard_disk_cache(plus_one)
print(plus_one(41))
"""


def test_an_index_naming_a_class_that_is_gone_is_dropped_and_the_loop_compiles(tmp_path) -> None:
    """An upgrade leaves the old cache beside the new sources; numba unpickles an index before
    it checks that it is fresh, so an index naming a renamed packed class failed every run."""
    (tmp_path / "tiny_loop.py").write_text(TINY, encoding="utf-8")
    call = [sys.executable, "-c", CALL.format(folder=str(tmp_path))]
    assert subprocess.run(call, capture_output=True, text=True, check=True).stdout.strip() == "42"
    (index,) = (tmp_path / "__pycache__").glob("tiny_loop.plus_one-*.nbi")
    import numba

    version = pickle.dumps(numba.__version__, protocol=-1)
    # What an index of an older robustarm holds: a reference to a class this one does not have.
    index.write_bytes(version + b"crobustarm.fast.packed\nFixedRhoPacked\n.")
    with pytest.raises(AttributeError):
        pickle.loads(index.read_bytes()[len(version) :])
    done = subprocess.run(call, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == "42"
    with index.open("rb") as f:  # rewritten, readable: the next process loads from it
        assert pickle.load(f) == numba.__version__
        _stamp, overloads = pickle.loads(f.read())
    assert len(overloads) == 1


FACTORY = """
import numba


def make(k):
    def add(x):
        return x + k

    return numba.njit(cache=True)(add)
"""

WRITER = """
import sys
import time

sys.path.insert(0, {folder!r})
import numba
from numba.core import caching

from robustarm.fast.compiled import guard_disk_cache

k, load_sleep, data_sleep, start_at = {k}, {load_sleep}, {data_sleep}, {start_at}
numba.njit(lambda x: x + 1)(1)  # numba's own start-up, before the race
load, save_data = caching.IndexDataCacheFile._load_index, caching.IndexDataCacheFile._save_data


def slow_load(self):  # the index is read, then the other writer reads the same one
    index = load(self)
    time.sleep(load_sleep)
    return index


def slow_save_data(self, name, data):
    time.sleep(data_sleep)
    save_data(self, name, data)


caching.IndexDataCacheFile._load_index = slow_load
caching.IndexDataCacheFile._save_data = slow_save_data
from factory import make

f = make(k)
guard_disk_cache(f)
time.sleep(max(0.0, start_at - time.time()))
print(f(0))
"""

READER = """
import sys

sys.path.insert(0, {folder!r})
from factory import make

print(make(1)(0), make(2)(0))
"""


@pytest.mark.slow
def test_two_processes_saving_two_loops_at_once_each_find_their_own_code(tmp_path) -> None:
    """Two loops of one factory share numba's index; two processes saving them at once each
    read the same index and took the same data file. Timed so that, unguarded, the index ends
    up naming process 2's loop while the data file holds process 1's (a reader then got 1 for
    make(2)(0)); with the lock the second save reads the first one's index."""
    import time

    (tmp_path / "factory.py").write_text(FACTORY, encoding="utf-8")
    start_at = time.time() + 3.0  # both processes started and warm by then

    def writer(k: int, load_sleep: float, data_sleep: float) -> subprocess.Popen[str]:
        code = WRITER.format(
            folder=str(tmp_path), k=k, load_sleep=load_sleep, data_sleep=data_sleep,
            start_at=start_at,
        )  # fmt: skip
        return subprocess.Popen(
            [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )

    # Index read at +1.0 s and +1.5 s, written at +2.0 and +3.0; data written at +4.5 and +3.0.
    writers = [writer(1, 1.0, 2.5), writer(2, 1.5, 0.0)]
    outputs = [w.communicate(timeout=120) for w in writers]
    assert [w.returncode for w in writers] == [0, 0], [err[-2000:] for _, err in outputs]
    assert [out.strip() for out, _ in outputs] == ["1", "2"]
    read = [sys.executable, "-c", READER.format(folder=str(tmp_path))]
    done = subprocess.run(read, capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["1", "2"]


def test_each_loop_has_a_name_of_its_own() -> None:
    """numba names compiled code by qualified name, a per-process counter and the argument
    types, not by the closure's contents; the loops of one factory that take the same argument
    types (the batch loops take arrays only) need names of their own (``named_for``)."""
    from robustarm.fast import loops
    from robustarm.fast.packed import MODEL_FAMILIES
    from robustarm.fast.packing import LAWS

    keys = [(law, m, p) for law in range(len(LAWS)) for m in MODEL_FAMILIES for p in MODEL_FAMILIES]
    for make in (loops.single_loop, loops.batch_loop):
        names = {make(*key).py_func.__qualname__ for key in keys}
        assert len(names) == len(keys)
