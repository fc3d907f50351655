"""Target 4, the compiled rigid-body tree: the whole Panda loop compiled against Pinocchio.

The issue's yardstick is "the summed Pinocchio call cost of the same run": the time of exactly
the Pinocchio calls that the reference loop makes for a run of that length, timed as a tight
Python loop of those calls only, on the states the run went through. Per sample the computed
torque law makes one ``rnea`` on the controller's model; the robust law (online ρ, V̇ from the
plant) one ``crba`` and one ``nonLinearEffects`` on the controller's model and one ``aba`` on the
plant (the privileged q̈); each RK4 step makes four ``aba`` on the plant. The compiled loop makes
the same calls to the recursions of :mod:`robustarm.models.tree.recursions.rigid_body` taped into
straight-line C, so the ratio
compiled / calls is the cost of the whole loop against the cost of Pinocchio's calls alone.

The Panda of the bundled experiments: a 1 kg payload on the plant that the controller's model
(every body's mass and inertia 20 % high) does not know, sinusoids around the home pose.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
OMEGA = (1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2)


def _setup() -> tuple[Any, Any, dict[str, Any]]:
    from robustarm import AdaptiveRho, ComputedTorque, Plant, RobustInverseDynamics
    from robustarm.models.robots import load_robot
    from robustarm.models.tree.wrong_copy import ParameterChange, wrong_copy
    from robustarm.trajectories import Sinusoid

    panda = load_robot("panda")
    changes = [
        ParameterChange(joint, quantity, "scale", 1.2)
        for joint in panda.joint_names
        for quantity in ("mass", "inertia")
    ]
    wrong = wrong_copy(panda, changes)
    traj = Sinusoid(offset=HOME, amplitude=(0.3,) * 7, omega=OMEGA, phase=(-np.pi / 2,) * 7)
    kp, kd = [100.0] * 7, [20.0] * 7
    laws = {
        "computed torque": ComputedTorque(wrong, kp, kd),
        "robust (online ρ, V̇ from the plant)": RobustInverseDynamics(
            wrong, kp, kd, AdaptiveRho(100.0), epsilon=0.05
        ),
    }
    return Plant(panda.with_payload(1.0)), traj, laws


def pinocchio_calls(plant: Any, controller: Any, result: Any) -> tuple[Callable[[], None], str]:
    """A tight loop of the Pinocchio calls the reference loop makes for ``result``'s run (at its
    states and torques), and what they are."""
    import pinocchio as pin

    from robustarm.control.computed_torque import ComputedTorque

    ptree, ctree = plant.model.tree, controller.model.tree
    pdata, cdata = ptree.createData(), ctree.createData()
    q = [np.ascontiguousarray(row) for row in result.q]
    dq = [np.ascontiguousarray(row) for row in result.dq]
    tau = [np.ascontiguousarray(row) for row in result.tau]
    ticks = len(q)
    aba, rnea, crba, nle = pin.aba, pin.rnea, pin.crba, pin.nonLinearEffects
    if type(controller) is ComputedTorque:
        y = [np.ascontiguousarray(row) for row in result.signals["y"]]

        def run() -> None:
            for k in range(ticks - 1):
                rnea(ctree, cdata, q[k], dq[k], y[k])
                for _ in range(4):
                    aba(ptree, pdata, q[k], dq[k], tau[k])
            rnea(ctree, cdata, q[-1], dq[-1], y[-1])

        return run, f"(rnea + 4 aba) × {ticks - 1} + rnea"

    def run() -> None:
        for k in range(ticks - 1):
            crba(ctree, cdata, q[k])
            nle(ctree, cdata, q[k], dq[k])
            aba(ptree, pdata, q[k], dq[k], tau[k])
            for _ in range(4):
                aba(ptree, pdata, q[k], dq[k], tau[k])
        crba(ctree, cdata, q[-1])
        nle(ctree, cdata, q[-1], dq[-1])
        aba(ptree, pdata, q[-1], dq[-1], tau[-1])

    return run, f"(crba + nle + aba + 4 aba) × {ticks - 1} + crba + nle + aba"


def bench_trees(quick: bool) -> list[Any]:
    """The rows of target 4's compiled tree (see the module docstring)."""
    from robustarm import simulate
    from robustarm.bench.common import _paired_times, _row, _times

    plant, traj, laws = _setup()
    t_final = 1.0 if quick else 10.0
    repeats = 3 if quick else 7
    q0 = np.array(HOME)
    rows: list[Any] = []
    for law, controller in laws.items():

        def compiled_run(c: Any = controller) -> Any:
            return simulate(plant, c, traj, t_final=t_final, q0=q0, engine="compiled")

        calls, what = pinocchio_calls(plant, controller, compiled_run())
        ts_compiled, ts_calls, paired = _paired_times(compiled_run, calls, repeats)
        ts_ref = _times(
            lambda c=controller: simulate(
                plant, c, traj, t_final=t_final, q0=q0, engine="reference"
            ),
            1 if quick else 3,
        )
        fast = float(np.median(ts_compiled))
        target = "4 Panda tree"
        rows += [
            _row(
                target,
                f"simulate(), compiled tree, {law}, wrong model, {t_final:g} s (1 kHz, RK4)",
                ts_compiled,
                baseline="summed Pinocchio call cost of the same run",
                ratio=paired,
                ratio_means="compiled / calls, the median of alternated pairs",
                goal="≤ 0.3",  # #25's target (≤ 1.5 before it)
                met=paired <= 0.3,
            ),
            _row(target, f"summed Pinocchio call cost, {what}, tight Python loop", ts_calls),
            _row(
                target,
                f"simulate(engine='reference'), {law}, {t_final:g} s",
                ts_ref,
                baseline="simulate(), compiled tree",
                ratio=float(np.median(ts_ref)) / fast,
                ratio_means="reference / compiled",
            ),
        ]
    return rows
