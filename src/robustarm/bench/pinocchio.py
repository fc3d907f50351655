"""Target 4: the Panda through Pinocchio (reference path and compiled tree)."""

from __future__ import annotations

import numpy as np

from robustarm.bench.common import Row, _row, _times

# -- target 4: Pinocchio -------------------------------------------------------------------------


def bench_panda(quick: bool) -> list[Row]:
    from robustarm import ComputedTorque, Plant, simulate
    from robustarm.bench.baselines import panda as hand
    from robustarm.models.robots import load_robot
    from robustarm.trajectories import Sinusoid

    panda = load_robot("panda")
    n = panda.n
    t_final = 0.3 if quick else 2.0
    kp, kd = [100.0] * n, [20.0] * n
    traj = Sinusoid.raised_cosine(start=(0.0,) * n, amplitude=(0.3,) * n, omega=(1.0,) * n)
    c = ComputedTorque(panda, kp, kd)
    t = np.arange(round(t_final / 1e-3) + 1) * 1e-3
    ref = traj(t)
    refs = np.ascontiguousarray(np.stack([ref.q, ref.dq, ref.ddq]))
    tree = panda.pinocchio_model()
    Kp, Kd = np.diag(kp), np.diag(kd)
    repeats = 3 if quick else 5
    ts_hand = _times(lambda: hand.run(tree, Kp, Kd, refs, 1e-3), repeats)
    ts_api = _times(
        lambda: simulate(Plant(panda), c, traj, t_final=t_final, engine="reference"), repeats
    )
    calls = hand.call_cost(tree, refs) * (len(t) - 1)
    api, hand_m = float(np.median(ts_api)), float(np.median(ts_hand))
    return [
        _row(
            "4 Panda",
            f"simulate(), reference engine (lean: aba/rnea), CT, {t_final:g} s",
            ts_api,
            baseline="minimal Python loop (pin.aba, pin.rnea)",
            ratio=api / hand_m,
            ratio_means="simulate / hand",
            goal="≤ 1.2",
            met=api / hand_m <= 1.2,
        ),
        _row(
            "4 Panda",
            "minimal Python loop (pin.aba ×4 + pin.rnea per tick)",
            ts_hand,
            baseline="summed Pinocchio call cost",
            ratio=hand_m / calls,
            ratio_means="loop / calls",
        ),
        Row(
            "4 Panda",
            "summed Pinocchio call cost (4 aba + 1 rnea per tick, from Python)",
            calls * 1e3,
            "",
            "ms",
            goal="compiled tree ≤ 0.3× this: see 4 Panda tree",
        ),
    ]


def bench_trees(quick: bool) -> list[Row]:
    from robustarm.bench.trees import bench_trees as rows

    return rows(quick)
