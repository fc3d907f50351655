from __future__ import annotations

import numpy as np
import pytest

from robustarm.metrics import tracking_metrics


def test_metrics_on_known_signals() -> None:
    t = np.arange(5) * 0.5  # 0 .. 2 s; late window: t >= 1
    e = np.array([[1.0, -2.0], [0.5, 0.0], [-0.2, 0.1], [0.1, -0.3], [0.0, 0.2]])
    tau = np.array([[1.0, 0.0], [2.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, -1.0]])
    m = tracking_metrics(t, e, tau)
    np.testing.assert_allclose(m["max_error"], [1.0, 2.0])
    np.testing.assert_allclose(m["late_max_error"], [0.2, 0.3])
    np.testing.assert_allclose(m["late_rms_error"], np.sqrt(np.mean(e[2:] ** 2, axis=0)))
    np.testing.assert_allclose(m["rms_error"], np.sqrt(np.mean(e**2, axis=0)))
    np.testing.assert_allclose(m["final_error"], [0.0, 0.2])
    np.testing.assert_allclose(m["max_torque"], [2.0, 1.0])
    np.testing.assert_allclose(m["torque_total_variation"], [1 + 2 + 1 + 0, 1 + 0 + 2])
    # ∫‖u‖² dt with u held over each 0.5 s period (the last sample holds for 0 s).
    assert m["control_effort"] == pytest.approx(0.5 * (1 + 4 + 1 + 2))


def test_metrics_reduce_over_time_for_batches() -> None:
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 11)
    e, tau = rng.normal(size=(3, 11, 2)), rng.normal(size=(3, 11, 2))
    batch = tracking_metrics(t, e, tau)
    for i in range(3):
        single = tracking_metrics(t, e[i], tau[i])
        for key, value in single.items():
            np.testing.assert_allclose(batch[key][i], value)


def test_settling_time() -> None:
    t = np.arange(6) * 1.0
    e = np.array([[1.0, 0], [0.005, 0], [0.02, 0], [0.0, 0.009], [0.0, 0.0], [0.001, 0.0]])
    assert tracking_metrics(t, e, np.zeros_like(e))["settling_time"] == 3.0
    e[-1, 0] = 0.5
    assert np.isnan(tracking_metrics(t, e, np.zeros_like(e))["settling_time"])
    assert tracking_metrics(t, np.zeros_like(e), np.zeros_like(e))["settling_time"] == 0.0
