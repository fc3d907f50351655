"""Target 2: a batch of perturbed two-link plants beside a hand-written prange loop."""

from __future__ import annotations

import dataclasses

import numpy as np

from robustarm.bench.common import Row, _times
from robustarm.bench.single import two_link_setup

# -- target 2: a batch ---------------------------------------------------------------------------


def bench_batch(quick: bool) -> list[Row]:
    import numba

    from robustarm import seed_reference
    from robustarm.bench.baselines import two_link as hand
    from robustarm.fast import simulate_batch

    B = 200 if quick else 1000
    t_final = 1.0 if quick else 10.0
    steps = round(t_final / 1e-3)
    rng = np.random.default_rng(0)
    rows = []
    for robust in (False, True):
        plant, c, wrong, kp, kd = two_link_setup(robust)
        theta = np.tile(plant.model.theta, (B, 1))
        theta[:, 4:8] *= rng.uniform(0.8, 1.2, size=(B, 4))

        def run(theta=theta, c=c, plant=plant) -> None:
            simulate_batch(
                plant,
                c,
                seed_reference(),
                t_final=t_final,
                plant_params=theta,
                keep_series=False,
            )

        ts = _times(run, 2 if quick else 3)
        rate = B * (steps + 1) / float(np.median(ts))
        law = "online ρ" if robust else "computed torque"
        case = (f"simulate_batch, {B} perturbed two-link × {t_final:g} s, {law}, "
                f"metrics only, {numba.get_num_threads()} threads")  # fmt: skip
        spread = f"{B * (steps + 1) / max(ts) / 1e6:.3g}–{B * (steps + 1) / min(ts) / 1e6:.3g}"
        row = Row("2 batch", case, rate / 1e6, spread, "M steps/s", samples=ts,
                  baseline="hand-written numba prange: not run with --quick")  # fmt: skip
        if quick:  # the prange yardstick's cold compile (4 s) is the full bench's
            rows.append(row)
            continue
        Q = c.Q if robust else np.zeros((4, 4))
        ts_hand = _times(
            lambda theta=theta, Q=Q, robust=robust, wrong=wrong, kp=kp, kd=kd: hand.run_batch(
                theta, wrong.theta, kp, kd, Q, 1000.0, robust, steps, 1e-3
            ),
            3,
        )
        rate_hand = B * (steps + 1) / float(np.median(ts_hand))
        rows.append(
            dataclasses.replace(
                row,
                baseline="hand-written numba prange",
                ratio=rate / rate_hand,
                ratio_means="rate / hand rate",
                goal="≥ 1.0× the hand rate",  # #25's target (#13's ≥ 0.8× before it)
                met=rate / rate_hand >= 1.0,
            )
        )
        rows.append(
            Row(
                "2 batch",
                f"hand-written numba prange, {law}",
                rate_hand / 1e6,
                f"{B * (steps + 1) / max(ts_hand) / 1e6:.3g}–"
                f"{B * (steps + 1) / min(ts_hand) / 1e6:.3g}",
                "M steps/s",
                samples=ts_hand,
            )
        )
    return rows
