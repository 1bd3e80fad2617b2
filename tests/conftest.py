"""Shared fixtures: a seeded generator and the built-in arms."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import robots
from dynamics.model import Arm

BUILTIN = ("puma560", "stanford", "ur5", "panda")


@pytest.fixture
def rng() -> np.random.Generator:
    """A fresh generator with a fixed seed (tests print their failing inputs)."""
    return np.random.default_rng(1973)


@pytest.fixture(params=BUILTIN)
def builtin_arm(request: pytest.FixtureRequest) -> Arm:
    """Each built-in arm in turn."""
    return robots.get(request.param)


def random_q(arm: Arm, rng: np.random.Generator, m: int) -> np.ndarray:
    """m configurations (m, n) uniform within the joint limits."""
    return rng.uniform(arm.min_position, arm.max_position, size=(m, arm.dof))
