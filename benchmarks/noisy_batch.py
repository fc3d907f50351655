"""#25's real-arm batch: 1,000 perturbed two-link plants under ``seed_noisy``'s conditions.

    python benchmarks/noisy_batch.py [--runs 1000] [--repeats 4]

The shipped experiment ``seed_noisy`` (encoder noise on q and q̇, quantization, torque limits,
the grasp at 5 s; its law reads the plant's q̈ for V̇) with the one-sample delay added, as a
batch of ``--runs`` plants whose link masses are drawn ±30 %, 10 s, metrics only, on every
core; beside it the same batch without the conditions (the plant's model alone, no sensors, no
delay). The two are timed in alternation and the ratio of the medians printed, with a 1 s run
through the reference loop for the speed-up. Not part of ``robustarm bench``: it
takes about half a minute.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from robustarm import Plant, simulate
from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.experiments import bundled_experiments
from robustarm.fast import simulate_batch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=4)
    args = parser.parse_args()
    experiment = build(load_experiment(bundled_experiments()["seed_noisy"]))
    sensors = experiment.options.sensors
    theta = np.tile(experiment.plant.model.theta, (args.runs, 1))
    theta[:, 4:6] *= np.random.default_rng(0).uniform(0.7, 1.3, (args.runs, 2))  # m_l1, m_l2
    bare = Plant(experiment.plant.model)
    law, trajectory = experiment.controller, experiment.trajectory

    def noisy() -> object:
        return simulate_batch(experiment.plant, law, trajectory, t_final=10.0,
                              plant_params=theta, keep_series=False, sensors=sensors,
                              delay_samples=1)  # fmt: skip

    def ideal() -> object:
        return simulate_batch(bare, law, trajectory, t_final=10.0, plant_params=theta,
                              keep_series=False)  # fmt: skip

    noisy(), ideal()  # the loops built and loaded
    times: dict[str, list[float]] = {"with the conditions": [], "without them": []}
    for _ in range(args.repeats):
        for name, batch in (("with the conditions", noisy), ("without them", ideal)):
            start = time.perf_counter()
            batch()
            times[name].append(time.perf_counter() - start)
    steps = args.runs * 10_001
    for name, ts in times.items():
        rates = ", ".join(f"{steps / t / 1e6:.2f}" for t in ts)
        print(f"{name}: {rates} M steps/s")
    median = {name: statistics.median(ts) for name, ts in times.items()}
    print(f"ratio {median['without them'] / median['with the conditions']:.2f}")
    start = time.perf_counter()
    simulate(experiment.plant, law, trajectory, t_final=1.0, sensors=sensors, delay_samples=1,
             engine="reference")  # fmt: skip
    reference = 1_001 / (time.perf_counter() - start)  # steps/s of a 1 s run
    print(f"reference loop {reference / 1e3:.1f} k steps/s: the batch "
          f"{steps / median['with the conditions'] / reference:,.0f}x it")  # fmt: skip


if __name__ == "__main__":
    main()
