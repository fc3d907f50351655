"""#24's MuJoCo targets: a 10 s Panda run on a MuJoCo plant, and a campaign of MuJoCo Pandas."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from robustarm.bench.common import Row, _row, _times

# A campaign of MuJoCo Pandas: the tip payload uniform in 0-2 kg (docs/howto/mujoco.md).
CAMPAIGN = """name = "panda_mujoco"
base = "panda_computed_torque"
samples = {samples}
seed = 7
chunk_size = 10

[set]
"plant.engine" = "mujoco"
"simulation.t_final" = {t_final}

[[distributions]]
type = "uniform"
target = "plant.payload"
low = 0.0
high = 2.0
name = "payload"
"""


def bench_mujoco(quick: bool) -> list[Row]:
    import importlib.util

    if importlib.util.find_spec("mujoco") is None:
        return [Row("6 MuJoCo", "MuJoCo not run: the mujoco package is missing", float("nan"),
                    "", "")]  # fmt: skip
    import importlib

    from robustarm.config import load_experiment
    from robustarm.config.builders import build
    from robustarm.experiments import resolve_experiment
    from robustarm.fast.controller_lib import CompiledController

    simulate_module = importlib.import_module("robustarm.simulate")
    t_final = 1.0 if quick else 10.0
    repeats = 1 if quick else 5
    rows: list[Row] = []
    for name, law in (("panda_computed_torque", "computed torque"),
                      ("panda_robust", "robust, V̇ by difference")):  # fmt: skip
        sets = (f"simulation.t_final={t_final}", "plant.engine=mujoco",
                "controller.vdot_source=difference")  # fmt: skip
        e = build(load_experiment(resolve_experiment(name), sets[:2] if "torque" in law else sets))
        q, dq = e.options.initial_state(e.plant.n)

        def compiled(e=e):  # type: ignore[no-untyped-def]
            return simulate_module.run_simulation(e.plant, e.controller, e.trajectory,
                                                  e.options, engine="compiled")  # fmt: skip

        def driven(e=e, q=q, dq=dq):  # type: ignore[no-untyped-def]
            c = CompiledController(e.controller)
            return simulate_module._simulate_reference(
                e.plant, c, e.trajectory, e.options, q=q, dq=dq, sensors=None, progress=None
            )

        ts = _times(compiled, repeats)
        ts_driven = _times(driven, 1 if quick else 3)
        median = sorted(ts)[len(ts) // 2]
        rows += [
            _row("6 MuJoCo", f"Panda on MuJoCo, {law}, {t_final:g} s: the compiled loop "
                 "calling mj_step", ts, baseline="the Python loop around mj_step (C law)",
                 ratio=median / sorted(ts_driven)[len(ts_driven) // 2],
                 ratio_means="compiled / Python loop", goal="< 1000 ms" if not quick else "",
                 met=(median < 1.0) if not quick else None),
            _row("6 MuJoCo", f"Panda on MuJoCo, {law}, {t_final:g} s: the Python loop around "
                 "mj_step, the exported C law", ts_driven),
        ]  # fmt: skip
    samples = 4 if quick else 200
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "panda_mujoco.toml"
        path.write_text(CAMPAIGN.format(samples=samples, t_final=t_final), encoding="utf-8")
        from robustarm.workflows.campaign.grid import load_campaign
        from robustarm.workflows.campaign.runner import run_campaign

        start = time.perf_counter()
        outcome = run_campaign(load_campaign(path), Path(folder) / "out", progress=False)
        wall = time.perf_counter() - start
    if outcome.failures or outcome.n_done != samples:
        return [*rows, Row("6 MuJoCo", "the campaign failed", float("nan"), "", "")]
    case = f"campaign of {samples} MuJoCo Pandas × {t_final:g} s (payload 0-2 kg, CT), every core"
    rows.append(Row("6 MuJoCo", case, wall, "", "s", goal="" if quick else "< 120 s",
                    met=None if quick else wall < 120))  # fmt: skip
    return rows
