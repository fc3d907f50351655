"""The parametrisation of robustarm tune: designs ↔ experiment overrides (no simulation)."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.config import ConfigError, apply_override, load_table
from robustarm.control.lyapunov import lyapunov_matrix
from robustarm.experiments import bundled_experiments
from robustarm.workflows.tune import space

# The seed's design: K_P = diag(49, 68), K_D = diag(15, 28), no P, ε = 0.07, K = 1000.
TABLE = load_table(bundled_experiments()["seed_adaptive_k1000_eps007"])


def test_natural_start_round_trips_to_the_gains() -> None:
    p = space.NaturalParameter("natural", (2.0, 40.0), (0.4, 3.0))
    start = p.start(TABLE, 2)
    assert start is not None
    (kp_key, kp), (kd_key, kd) = p.overrides(start, 2)
    assert (kp_key, kd_key) == ("controller.Kp", "controller.Kd")
    assert kp == pytest.approx([49, 68]) and kd == pytest.approx([15, 28])


def test_lyapunov_weight_sets_the_sliding_surface_rate() -> None:
    """z = q12 e + q22 ė for one joint: the surface's rate q12/q22 is w K_D / (w + K_P)."""
    p = space.LyapunovWeightParameter("lyapunov_weight", 0.3, 3000.0)
    for w in (1.0, 1000.0):
        ((key, P),) = p.overrides({"P_w[1]": w, "P_w[2]": w}, 2)
        Q = lyapunov_matrix(np.diag([49.0, 68.0]), np.diag([15.0, 28.0]), np.array(P))
        rate = Q[2, 0] / Q[2, 2]
        assert key == "controller.P"
        assert rate == pytest.approx(w * 15 / (w + 49), rel=1e-9)
    assert p.start(TABLE, 2) == {"P_w[1]": 1.0, "P_w[2]": 1.0}  # no P: the identity


def test_times_scales_by_a_tuned_value_and_starts_from_the_ratio() -> None:
    eps = space.FloatParameter("float", "controller.epsilon", 0.01, 10.0, log=True)
    rho_max = space.FloatParameter(
        "float", "controller.rho.rho_max", 10.0, 1e6, log=True, name="r", default=700.0,
        times="controller.epsilon",
    )  # fmt: skip
    design = space.overrides([eps, rho_max], {"epsilon": 0.5, "r": 100.0}, 2, TABLE)
    assert dict(design) == {"controller.epsilon": 0.5, "controller.rho.rho_max": 50.0}
    assert space.start([eps, rho_max], TABLE, 2) == {"epsilon": 0.07, "r": pytest.approx(1e4)}
    # leakage is not in the file: the schema's default (0) is the start.
    leak = space.FloatParameter("float", "controller.rho.leakage", 0.0, 2.0)
    assert leak.start(TABLE, 2) == {"leakage": 0.0}


def test_override_indexes_an_array_of_tables() -> None:
    table = {"model": {"changes": [{"value": 1.2}, {"value": 1.2}]}}
    apply_override(table, "model.changes.1.value=0.9")
    assert table["model"]["changes"] == [{"value": 1.2}, {"value": 0.9}]
    with pytest.raises(ConfigError, match="index 0 to 1"):
        apply_override(table, "model.changes.2.value=0.9")


def test_shipped_tuning_files_read() -> None:
    """Every shipped file parses (cheap); the two-link one is also fully checked and starts at
    the seed's design as trial 0 (inside every range)."""
    from robustarm.workflows.tune import load_tuning, read_tuning_file, shipped_tunings

    files = shipped_tunings()
    assert {"two_link_30pct", "panda_20pct", "payload", "scara"} <= set(files)
    for path in files.values():
        assert read_tuning_file(path).parameters
    tuning = load_tuning(files["two_link_30pct"])
    assert tuning.compiled and tuning.start is not None
    assert space.within(tuning.file.parameters, tuning.start, tuning.joints)
    assert tuning.start["omega_n[1]"] == pytest.approx(7.0)
