"""Fixtures of the identification tests."""

from __future__ import annotations

import pytest

from robustarm.models.robots import load_robot


@pytest.fixture(scope="session")
def panda_start() -> object:
    return load_robot("panda")
