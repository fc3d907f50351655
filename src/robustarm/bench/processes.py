"""Targets 5 and 6: start-up of a fresh process and the memory of a large batch."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

import numpy as np

from robustarm.bench.common import Row, _spread

# -- target 5 and 6: subprocesses ----------------------------------------------------------------

_FIRST_RUN = """
import time
tb = time.perf_counter()
import robustarm
t0 = time.perf_counter()
from robustarm import (
    AdaptiveRho, Plant, RobustInverseDynamics, TwoLinkArm, seed_reference, simulate
)
t1 = time.perf_counter()
wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
c = RobustInverseDynamics(wrong, [49, 68], [15, 28], AdaptiveRho(1000))
simulate(Plant(TwoLinkArm()), c, seed_reference(), t_final=10.0)
t2 = time.perf_counter()
from robustarm.fast import simulate_batch
import numpy as np
theta = np.tile(TwoLinkArm().theta, (2, 1))
simulate_batch(Plant(TwoLinkArm()), c, seed_reference(), t_final=0.01, plant_params=theta)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, t0 - tb)
"""


def _python(code: str, env: dict[str, str] | None = None) -> str:
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, **(env or {})},
    )
    return out.stdout.strip().splitlines()[-1]


def bench_startup(quick: bool) -> list[Row]:
    warm = [[float(x) for x in _python(_FIRST_RUN).split()] for _ in range(3)]
    bare = [w[3] for w in warm]
    rows = [
        Row(
            "5 start-up",
            "import robustarm alone (fresh process; the names load on first use)",
            float(np.median(bare)) * 1e3,
            _spread(bare),
            "ms",
            goal="< 500 ms",
            met=float(np.median(bare)) < 0.5,
        ),
        Row(
            "5 start-up",
            "import robustarm's run API: the model, law, plant and simulate (fresh process)",
            float(np.median([w[0] for w in warm])) * 1e3,
            _spread([w[0] for w in warm]),
            "ms",
        ),
        Row(
            "5 start-up",
            "first 10 s run in a fresh process (compiled code cached on disk)",
            float(np.median([w[1] for w in warm])) * 1e3,
            _spread([w[1] for w in warm]),
            "ms",
            goal="< 300 ms",  # #25's target (500 ms before it)
            met=float(np.median([w[1] for w in warm])) < 0.3,
        ),
        Row(
            "5 start-up",
            "first batch in a fresh process (cached)",
            float(np.median([w[2] for w in warm])) * 1e3,
            _spread([w[2] for w in warm]),
            "ms",
        ),
    ]
    if not quick:
        with tempfile.TemporaryDirectory() as cache:
            cold = [float(x) for x in _python(_FIRST_RUN, {"ROBUSTARM_CACHE": cache}).split()]
        rows += [
            Row("5 start-up", "cold compile: first run, empty cache", cold[1] * 1e3, "", "ms"),
            Row("5 start-up", "cold compile: first batch (parallel loop)", cold[2] * 1e3, "", "ms"),
        ]
    return rows


_MEMORY = """
import resource, time
import numpy as np
from robustarm import AdaptiveRho, Plant, RobustInverseDynamics, TwoLinkArm, seed_reference
from robustarm.fast import simulate_batch
B, T, EVERY = {B}, {T}, {EVERY}
wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
c = RobustInverseDynamics(wrong, [49, 68], [15, 28], AdaptiveRho(1000), epsilon=0.07)
theta = np.tile(TwoLinkArm().theta, (B, 1))
theta[:, 4:8] *= np.random.default_rng(0).uniform(0.8, 1.2, size=(B, 4))
t0 = time.perf_counter()
r = simulate_batch(
    Plant(TwoLinkArm()), c, seed_reference(), t_final=T, plant_params=theta, log_every=EVERY
)
t1 = time.perf_counter()
kept = sum(a.nbytes for a in (r.q, r.dq, r.tau)) + sum(a.nbytes for a in r.signals.values())
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(rss, kept / 2**20, t1 - t0, r.q.shape[1])
"""


def bench_memory(quick: bool) -> list[Row]:
    B, T, every = (1000, 1.0, 20) if quick else (10000, 10.0, 20)
    rss, kept, secs, rows_kept = (
        float(x) for x in _python(_MEMORY.format(B=B, T=T, EVERY=every)).split()
    )
    return [
        Row(
            "6 memory",
            f"simulate_batch of {B} runs × {T:g} s, metrics + every {every}th sample "
            f"({int(rows_kept)} rows of q, q̇, τ, ρ, V, V̇, z, w), peak RSS",
            rss,
            f"series {kept:.0f} MiB, {secs:.1f} s",
            "MiB",
            goal="< 1024 MiB",
            met=rss < 1024,
        ),
    ]
