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
from robustarm.fast.compiled import drop_unreadable_index
drop_unreadable_index(plus_one)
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
