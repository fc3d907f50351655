"""Benchmark of issue 14: ``robustarm identify`` on a Panda log of 20,000 records (7 joints).

The log is simulated and made to look real (6 % exact repeats, stamps jittering by ±0.3 ms,
skipped ticks, 5 % of torques from the previous tick, sensor noise 0.3 N·m): the true arm is the
URDF's with every mass and inertia 15 % higher and viscous and Coulomb friction. Run::

    python benchmarks/identify_panda.py [--out DIR]

It prints the wall time of the whole command (reading the CSV, cleaning, estimation, the
consistent fit, the bounds, writing) and the held-out RMS. Not a timed test.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def panda_log(csv: Path) -> None:
    """Write the benchmark's Panda log (20,000 records, made to look real) to ``csv``; needs
    the repository root and tests/workflows/identify on sys.path (see :func:`main`)."""
    from identify_arms import exciting, panda_true

    from robustarm.models.robots import load_robot
    from robustarm.workflows.identify import write_csv
    from robustarm.workflows.identify.synthetic import Faults, realistic, sampled_log

    start = load_robot("panda")
    log = sampled_log(panda_true(), exciting(start), 21.5)  # type: ignore[arg-type]
    faults = Faults(noise_tau=0.3, noise_q=1e-5, noise_dq=1e-3)
    real = realistic(log, faults, np.random.default_rng(0))
    keep = slice(0, 20_000)
    write_csv(csv, real.t[keep], real.q[keep], real.tau[keep], real.dq[keep])  # type: ignore[index]


def import_paths() -> Path:
    """Put the repository root (in place of this folder) and the identification tests' arms
    on sys.path; return the root."""
    root = Path(__file__).resolve().parents[1]
    sys.path[0] = str(root)
    sys.path.insert(1, str(root / "tests" / "workflows" / "identify"))
    return root


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None, help="keep the outputs here")
    args = parser.parse_args()
    import_paths()
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "panda.csv"
        panda_log(csv)
        out = args.out or Path(tmp) / "out"
        command = [sys.executable, "-m", "robustarm", "identify", str(csv), "--robot", "panda",
                   "--out", str(out), "--cutoff", "2"]  # fmt: skip
        started = time.perf_counter()
        done = subprocess.run(command, capture_output=True, text=True, check=True)
        seconds = time.perf_counter() - started
    held = [
        line
        for line in done.stdout.splitlines()
        if line.strip().startswith(("identified", "start"))
    ]
    print(f"robustarm identify, Panda, 20,000 records: {seconds:.1f} s wall")
    print("\n".join(held))


if __name__ == "__main__":
    main()
