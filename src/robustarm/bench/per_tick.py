"""Target 7: each controller's cost per tick against the 1 ms budget."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from robustarm.bench.common import Row, _times

# -- target 7: controller cost per tick ----------------------------------------------------------


def _per_tick(controller: Any, plant: Any, traj: Any, calls: int) -> float:
    q = np.full(plant.n, 0.05)
    dq = np.full(plant.n, 0.01)
    ref = traj(0.3)
    state = controller.init(q, dq, ref)
    oracle = (
        (lambda tau: plant.acceleration(q, dq, tau))
        if controller.needs_plant_acceleration
        else None
    )
    start = time.perf_counter()
    for k in range(calls):
        _tau, state = controller(0.3 + k * 1e-3, q, dq, ref, state, plant_acceleration=oracle)
    return (time.perf_counter() - start) / calls


def bench_controllers(quick: bool) -> list[Row]:
    from robustarm import (
        AdaptiveRho,
        BoundRho,
        ComputedTorque,
        FixedRho,
        Plant,
        RobustInverseDynamics,
        TwoLinkArm,
        seed_reference,
        simulate,
    )
    from robustarm.control import ConstantGain
    from robustarm.control.pd_plus import PDPlus
    from robustarm.models.closed_form.scara import ScaraArm
    from robustarm.models.robots import load_robot
    from robustarm.trajectories import Sinusoid

    calls = 300 if quick else 2000
    rows = []
    arms = {"two-link": TwoLinkArm(), "SCARA": ScaraArm(), "Panda": load_robot("panda")}
    for arm_name, arm in arms.items():
        n = arm.n
        kp, kd = [30.0] * n, [11.0] * n
        traj = (
            seed_reference()
            if n == 2
            else Sinusoid.raised_cosine(start=(0.0,) * n, amplitude=(0.1,) * n, omega=(1.0,) * n)
        )
        laws = {
            "ComputedTorque": ComputedTorque(arm, kp, kd),
            "robust FixedRho(16)": RobustInverseDynamics(arm, kp, kd, FixedRho(16)),
            "robust BoundRho": RobustInverseDynamics(arm, kp, kd, BoundRho(0.3, 5.0, 10.0, 0.5)),
            "robust AdaptiveRho, V̇ from plant": RobustInverseDynamics(
                arm, kp, kd, AdaptiveRho(1000)
            ),
            "robust AdaptiveRho, ε = 0.07": RobustInverseDynamics(
                arm, kp, kd, AdaptiveRho(1000), epsilon=0.07
            ),
            "robust AdaptiveRho, V̇ by difference": RobustInverseDynamics(
                arm, kp, kd, AdaptiveRho(15), vdot_source="difference"
            ),
            "PDPlus (constant gains)": PDPlus(
                arm, ConstantGain(tuple(kp)), ConstantGain(tuple(kd))
            ),
        }
        plant = Plant(arm)
        for name, c in laws.items():
            tick = _per_tick(c, plant, traj, calls)
            # The whole loop (plant integration included) per tick, compiled: the closed forms
            # and, since the trees are compiled too, the Panda. --quick times the two-link's
            # only: the others' loops are ones the test suite does not compile, and compiling
            # them was 25 of the quick bench's 80 s in CI.
            steps = 2000
            if quick and arm_name != "two-link":
                compiled = "whole compiled loop: not timed with --quick"
            else:
                ts = _times(lambda c=c, p=plant, tr=traj: simulate(p, c, tr, t_final=2.0), 3)
                compiled = f"whole compiled loop {np.median(ts) / (steps + 1) * 1e6:.2f} µs/tick"
                if simulate(plant, c, traj, t_final=2.0).diverged:
                    compiled += " (the run diverged: not a full run)"
            rows.append(
                Row(
                    "7 per tick",
                    f"{arm_name}: {name}, Python object call",
                    tick * 1e6,
                    compiled,
                    "µs",
                    goal="< 1000 µs",
                    met=tick < 1e-3,
                )
            )
        for name in EXPORTED:
            row = _exported_row(arm_name, name, laws[name], traj, 20_000 if quick else 200_000)
            rows += [row] if row is not None else []
    return rows


EXPORTED = ("ComputedTorque", "robust AdaptiveRho, V̇ by difference")
"""The laws whose ``robustarm export`` C is timed beside the Python objects."""
C_GOALS = {("two-link", EXPORTED[1]): 1.0, ("Panda", EXPORTED[1]): 10.0}
"""µs: the issue's targets for the exported step (#16); the rest are held to the 1 ms budget."""


def _exported_row(arm_name: str, name: str, controller: Any, traj: Any, calls: int) -> Row | None:
    """The exported C step's cost per tick (None where no C compiler is found)."""
    from robustarm import __version__
    from robustarm.codegen.source import Provenance
    from robustarm.export.check import CompilerMissingError
    from robustarm.export.command import controller_library
    from robustarm.export.timing import seconds_per_tick

    n = controller.model.n
    ref = traj(0.3)
    origin = Provenance("bench", __version__, "bench", 1e-3)
    try:
        lib = controller_library(controller, "bench", origin)
        tick = seconds_per_tick(
            lib, (np.full(n, 0.05), np.full(n, 0.01), ref.q, ref.dq, ref.ddq), calls
        )
    except CompilerMissingError:
        return None
    goal = C_GOALS.get((arm_name, name), 1000.0)
    return Row(
        "7 per tick",
        f"{arm_name}: {name}, exported C step (robustarm export, cc -O2)",
        tick * 1e6,
        f"{calls:,} calls timed in C",
        "µs",
        goal=f"<= {goal:g} µs",
        met=tick * 1e6 <= goal,
    )
