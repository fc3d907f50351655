from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from robustarm.models import TwoLinkArm, TwoLinkParams

# Spawned campaign workers unpickle a task defined in a test module by its name ("tests.…" under
# --import-mode=importlib); they inherit this process's path, which must reach the repository.
ROOT = str(Path(__file__).resolve().parents[1])
if ROOT not in sys.path:
    sys.path.append(ROOT)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def motors_on() -> TwoLinkArm:
    """The two-link arm with the motors of the issue's test: k_r = 100, m_m = 5, I_m = 0.01."""
    return TwoLinkArm(TwoLinkParams(k_r1=100, k_r2=100, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01))


@pytest.fixture
def seed_wrong_model() -> TwoLinkArm:
    """The controller's model of §3.2.2: â1 = 0.5, â2 = 0.7 (centres of mass unchanged)."""
    return TwoLinkArm().replace(a1=0.5, a2=0.7)
