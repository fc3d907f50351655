"""The compiled loops are found in numba's disk cache by a fresh process.

numba keys a cached closure by its cells' pickled contents; a loop that closed over a dispatcher
(which pickles with a fresh id in every process) was compiled again by every process — every
campaign worker recompiled its batch loop, 15–40 s each.
"""

from __future__ import annotations

import subprocess
import sys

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
