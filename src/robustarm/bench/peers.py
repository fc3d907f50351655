"""Peers where installed (MuJoCo in a Python loop)."""

from __future__ import annotations

from robustarm.bench.common import Row, _row, _times

# -- peers ---------------------------------------------------------------------------------------


def bench_peers(quick: bool) -> list[Row]:
    rows = []
    try:
        from robustarm.bench.baselines import mujoco_two_link
    except ImportError as error:
        return [Row("peers", f"MuJoCo not run: {error}", float("nan"), "", "")]
    t_final = 1.0 if quick else 10.0
    ts = _times(lambda: mujoco_two_link.run(t_final), 1 if quick else 3)
    rows.append(
        _row(
            "peers",
            f"MuJoCo {mujoco_two_link.version()} in a Python loop, two-link CT, RK4, {t_final:g} s",
            ts,
        )
    )
    return rows
