"""Targets 1 and 3: one 10 s run through the public API beside a hand-written loop."""

from __future__ import annotations

import numpy as np

from robustarm.bench.common import Row, _paired_times, _row, _times

# -- target 1 and 3: one run through the public API ----------------------------------------------


def two_link_setup(robust: bool):
    from robustarm import (
        AdaptiveRho,
        ComputedTorque,
        Plant,
        RobustInverseDynamics,
        TwoLinkArm,
    )

    wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
    kp, kd = [49.0, 68.0], [15.0, 28.0]
    if robust:
        c = RobustInverseDynamics(wrong, kp, kd, AdaptiveRho(1000))
    else:
        c = ComputedTorque(wrong, kp, kd)
    return Plant(TwoLinkArm()), c, wrong, kp, kd


def bench_two_link(quick: bool) -> list[Row]:
    from robustarm import seed_reference, simulate
    from robustarm.bench.baselines import two_link as hand

    t_final = 2.0 if quick else 10.0
    steps = round(t_final / 1e-3)
    repeats = 5 if quick else 15
    rows = []
    for robust in (True, False):
        law = "online ρ (K = 1000)" if robust else "computed torque"
        plant, c, wrong, kp, kd = two_link_setup(robust)
        Q = c.Q if robust else np.zeros((4, 4))
        args = (plant.model.theta, wrong.theta, kp, kd, Q, 1000.0, robust, steps, 1e-3)
        ts_api, ts_hand, paired = _paired_times(
            lambda c=c, plant=plant: simulate(plant, c, seed_reference(), t_final=t_final),
            lambda args=args: hand.run_numba(*args),
            repeats,
        )
        numpy_t = 1.0 if quick else t_final  # the NumPy loop is slow: time a shorter run
        nargs = (*args[:-2], round(numpy_t / 1e-3), 1e-3)
        ts_np = _times(lambda nargs=nargs: hand.run_numpy(*nargs), 1 if quick else 3)
        ts_np_scaled = [t * t_final / numpy_t for t in ts_np]
        ts_ref = _times(
            lambda c=c, plant=plant, numpy_t=numpy_t: simulate(
                plant, c, seed_reference(), t_final=numpy_t, engine="reference"
            ),
            1,
        )
        ts_ref = [t * t_final / numpy_t for t in ts_ref]
        api = float(np.median(ts_api))
        np_m = float(np.median(ts_np_scaled))
        target = "1 two-link" if robust else "1 two-link (CT)"
        rows += [
            _row(
                target,
                f"simulate(), compiled engine, {law}, {t_final:g} s",
                ts_api,
                baseline="hand-written numba loop",
                ratio=paired,
                ratio_means="simulate / hand, the median of alternated pairs",
                goal="≤ 1.0" if robust else "",  # #25's target (#13's ≤ 1.5 before it)
                met=(paired <= 1.0) if robust else None,
            ),
            _row(target, f"hand-written numba loop, {law}", ts_hand),
            _row(
                target,
                f"plain NumPy loop, {law} (scaled from {numpy_t:g} s)",
                ts_np_scaled,
                baseline="simulate(), compiled",
                ratio=np_m / api,
                ratio_means="NumPy / simulate",
                goal="≥ 100" if robust else "",
                met=(np_m / api >= 100) if robust else None,
            ),
            _row(
                target,
                f"simulate(engine='reference'), {law} (scaled)",
                ts_ref,
                baseline="simulate(), compiled",
                ratio=float(np.median(ts_ref)) / api,
                ratio_means="reference / compiled",
            ),
        ]
    return rows


def bench_scara(quick: bool) -> list[Row]:
    from robustarm import AdaptiveRho, Plant, RobustInverseDynamics, simulate
    from robustarm.bench.baselines import scara as hand
    from robustarm.models.closed_form.scara import ScaraArm, params_from_geometry
    from robustarm.models.scara_geometry import WRONG
    from robustarm.trajectories import Quintic

    t_final = 2.0 if quick else 10.0
    repeats = 5 if quick else 15
    real, wrong = ScaraArm(), ScaraArm(params_from_geometry(WRONG))
    kp, kd = [30.0] * 4, [11.0] * 4
    c = RobustInverseDynamics(wrong, kp, kd, AdaptiveRho(1000))
    traj = Quintic(
        times=(0.0, t_final / 2, t_final),
        points=((0, 0, 0, 0), (0.8, -0.5, 0.05, 1.0), (0.2, 0.4, 0.1, -0.5)),
    )
    plant = Plant(real)
    t = np.arange(round(t_final / 1e-3) + 1) * 1e-3
    ref = traj(t)
    refs = np.ascontiguousarray(np.stack([ref.q, ref.dq, ref.ddq]))
    args = (real.theta, wrong.theta, kp, kd, c.Q, 1000.0, True, refs, 1e-3)
    # --quick leaves the numba yardstick out: its cold compile was 7 of the quick bench's 45 s
    # (the two-link's, 2 s, keeps the yardsticks' path exercised)
    ts_hand = None if quick else _times(lambda: hand.run_numba(*args), repeats)
    ts_api = _times(lambda: simulate(plant, c, traj, t_final=t_final), repeats)
    numpy_steps = 1000 if quick else len(t)
    ts_np = _times(lambda: hand.run_numpy(*args[:-2], refs[:, :numpy_steps], 1e-3), 1)
    ts_np = [x * len(t) / numpy_steps for x in ts_np]
    api, np_m = float(np.median(ts_api)), float(np.median(ts_np))
    law = "online ρ (K = 1000)"
    case = f"simulate(), compiled engine, {law}, {t_final:g} s"
    if ts_hand is None:
        to_hand = [_row("3 SCARA", case, ts_api,
                        baseline="hand-written numba loop: not run with --quick")]  # fmt: skip
    else:
        ratio = api / float(np.median(ts_hand))
        to_hand = [
            _row("3 SCARA", case, ts_api, baseline="hand-written numba loop", ratio=ratio,
                 ratio_means="simulate / hand", goal="≤ 2", met=ratio <= 2),
            _row("3 SCARA", f"hand-written numba loop, {law}", ts_hand),
        ]  # fmt: skip
    return [
        *to_hand,
        _row(
            "3 SCARA",
            f"plain NumPy loop, {law} (scaled)",
            ts_np,
            baseline="simulate(), compiled",
            ratio=np_m / api,
            ratio_means="NumPy / simulate",
            goal="≥ 100",
            met=np_m / api >= 100,
        ),
    ]
