"""Issue #16's figures: every law × model family exported, compiled and run in the closed
loop in place of the Python controller for the experiment's whole duration (10 s unless said),
and the exported step's cost per tick.

    python benchmarks/export_check.py [--seconds 10] [--only SUBSTRING]

Prints one line per case: the largest relative torque difference against the Python law over
the run, the number of steps, the generated code's size, and the C step's µs per tick (timed in
C, :mod:`robustarm.export.timing`). Not part of the tests (they run the same cases for 0.1–0.5 s)
because the Lagrangian plant runs in Python at about 8 ms a step.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from robustarm import __version__
from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.experiments import resolve_experiment
from robustarm.export.check import check_library
from robustarm.export.command import export_library
from robustarm.export.timing import seconds_per_tick

D = ("controller.vdot_source=difference",)
SCARA = ("plant.robot=scara", "model.robot=scara_wrong")
CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    "two-link robust adaptive K=1000, ε=0.07, V̇ difference": ("seed_adaptive_k1000_eps007", D),
    "two-link robust adaptive K=1000, ε=0, V̇ difference": ("seed_adaptive_k1000", D),
    "two-link robust adaptive, filtered V̇, dead zone, V̇_th, leakage, ρ_max": (
        "seed_adaptive_k1000",
        (
            "controller.vdot_source=filtered_difference",
            "controller.rho={type='adaptive', rate=1000.0, rho0=2.0, dead_zone=0.001, "
            "vdot_threshold=-20.0, leakage=0.5, rho_max=20.0}",
        ),
    ),
    "two-link robust fixed ρ = 16": ("seed_fixed_rho16", D),
    "two-link robust bound ρ (eq. 3.34)": (
        "seed_fixed_rho16",
        ("controller.rho={type='bound', alpha=0.3, Q_M=10.0, Phi=50.0, B_M=0.1}", *D),
    ),
    "two-link computed torque": ("seed_ct_uncertain", ()),
    "two-link PD + gravity": ("seed_pd_gravity", ()),
    "two-link PID + gravity": ("seed_pd_gravity", ("controller.type=pid_gravity",
                                                  "controller.Ki=[40.0, 20.0]")),
    "two-link PD+ (nonlinear gains)": ("seed_pdplus_payload", ()),
    "two-link sliding mode": ("seed_sliding_mode", ()),
    "two-link Slotine–Li (π̂), anti-windup": ("seed_slotine_li",
                                              ("controller.torque_limit=[400.0, 150.0]",)),
    "SCARA closed form, robust ε=0.07": ("seed_scara_k1000_eps007", (*SCARA, *D)),
    "SCARA closed form, Slotine–Li": ("seed_scara_k1000", (*SCARA,
        "controller={type='slotine_li', Lambda=[5.0, 5.0, 5.0, 5.0], Kd=[0.5, 0.1, 20.0, "
        "0.0005], Gamma=[1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]}")),
    "Lagrangian chain (two-link), robust": ("seed_robust_payload",
                                            ("plant.robot=two_link_lagrange", *D)),
    "SCARA tree (Pinocchio), robust": ("seed_scara_k1000", D),
    "Panda tree, robust": ("panda_robust", D),
    "Panda tree, computed torque": ("panda_computed_torque", ()),
    "UR5 tree, robust": ("ur5_robust", D),
    "UR5 tree, computed torque": ("ur5_computed_torque", ()),
    "Panda tree, Slotine–Li": ("panda_slotine_li", ()),
    "Lagrangian chain (two-link), Slotine–Li": ("seed_robust_payload", (
        "plant.robot=two_link_lagrange",
        "controller={type='slotine_li', Lambda=[5.0, 5.0], Kd=[500.0, 200.0], "
        f"Gamma=[{', '.join(['50.0'] * 22)}]}}")),
}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    for case, (name, overrides) in CASES.items():
        if args.only not in case:
            continue
        sets = (*overrides, f"simulation.t_final={args.seconds}")
        experiment = build(load_experiment(resolve_experiment(name), sets))
        lib = export_library(experiment, version=__version__)
        start = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            result = check_library(lib, experiment, Path(tmp))
        wall = time.perf_counter() - start
        n, ref = experiment.plant.n, experiment.trajectory(0.3)
        inputs = (np.full(n, 0.05), np.full(n, 0.01), ref.q, ref.dq, ref.ddq)
        tick = seconds_per_tick(lib, inputs)
        lines = lib.source.count("\n") + lib.header.count("\n")
        print(f"{case}: {result.line()} (state {result.state_difference:.2g}, statuses "
              f"{result.statuses}, diverged {result.diverged}); {lines} lines; "
              f"{tick * 1e6:.3f} µs/tick in C; check {wall:.1f} s", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
