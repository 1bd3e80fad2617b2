"""Fixed-point recurrence against the float64 recurrence (and Pinocchio)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from dynamics import fixed, oracle, robots
from dynamics.errors import InvalidRequest


def test_q16_error_bound_puma() -> None:
    """Stated bound (fixed.py doc): with 16 fraction bits, over 2000 random
    states, max error < 0.02 N·m and < 1e-4 of each joint's effort limit
    (measured 0.005 N·m and 2.7e-5)."""
    stats = fixed.error_stats(robots.get("puma560"), 16, count=2000, seed=0)
    assert stats["max_abs"] < 0.02, stats
    assert stats["max_rel_effort"] < 1e-4, stats
    assert stats["rms"] < stats["max_abs"]


def test_more_bits_less_error_and_really_integer() -> None:
    arm = robots.get("stanford")
    errs = [fixed.error_stats(arm, f, count=300, seed=1)["max_abs"] for f in (8, 12, 16, 20)]
    for coarse, fine in itertools.pairwise(errs):
        assert fine < coarse / 4, errs
    assert errs[0] > 0.1  # 8 bits is visibly coarse: the arithmetic is not float


def test_single_state_matches_pinocchio_to_fixed_resolution() -> None:
    arm = robots.get("puma560")
    q, qd, qdd = np.array([0.1, 0.5, -1.0, 0.3, 0.7, -0.2]), np.full(6, 0.8), np.full(6, 1.5)
    ref = oracle.for_arm(arm).rnea(q, qd, qdd)
    np.testing.assert_allclose(fixed.torques(arm, q, qd, qdd, 20), ref, atol=1e-3)


def test_overflow_and_bad_format_raise() -> None:
    arm = robots.get("puma560")
    with pytest.raises(InvalidRequest):
        fixed.torques(arm, np.zeros(6), np.full(6, 1e4), np.zeros(6), frac_bits=24)
    with pytest.raises(InvalidRequest):
        fixed.torques(arm, np.zeros(6), np.zeros(6), np.zeros(6), frac_bits=0)
