"""Issue 15 items 2 and 3: the switching planner on long paths and under a
deadline. No time is asserted here (figures: ``benchmarks/bench_scale.py``);
what is checked is what the plans are: verified by ``planners.checks``, never
longer than stopping at every via, a deadline that cuts the search still
answers a verified plan, the waypoint cap names its limit."""

from __future__ import annotations

import numpy as np
import pytest

import planners
from dynamics import robots
from dynamics.errors import InvalidRequest
from planners import request, switching
from planners.checks.verify import verify
from planners.problem import MAX_WAYPOINTS

ARM = robots.get("puma560")


def path(n: int, seed: int = 0) -> list[dict[str, list[float]]]:
    """A seeded random walk of n waypoints inside 80 % of the Puma 560's range
    (free via velocities, rest at both ends)."""
    rng = np.random.default_rng(seed)
    lo, hi = 0.8 * ARM.min_position, 0.8 * ARM.max_position
    q = np.clip(np.cumsum(rng.uniform(-0.3, 0.3, (n, ARM.dof)), axis=0), lo, hi)
    return [{"q": x.tolist()} for x in q]


def test_long_path_verifies_and_beats_stopping() -> None:
    prob = request.build(ARM, path(300))
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    search = plan.info["search"]
    assert not search["late"]
    assert plan.duration < 0.85 * search["stop_duration"]


def test_deadline_answers_the_best_verified_plan_so_far() -> None:
    """A deadline far too short for 200 waypoints: the search stops (late), the plan
    is made from the best states found by then and verifies; it is no shorter
    than the full search's and no longer than stopping at every via."""
    prob = request.build(ARM, path(200, seed=1))
    full = switching.plan(prob)
    cut = switching.plan(prob, time_limit=1e-4)
    assert cut.info["search"]["late"] and not full.info["search"]["late"]
    assert cut.ok and verify(cut, prob).ok
    assert full.duration <= cut.duration <= cut.info["search"]["stop_duration"] * (1 + 1e-12)


def test_allowed_planning_time_reaches_the_switching_planner() -> None:
    result = planners.plan(ARM, path(200, seed=2), allowed_planning_time=1e-4)
    plan = result.plans["switching"]
    assert plan.status == "ok" and result.results["switching"].verification.ok
    assert plan.info["search"]["late"]


def test_waypoint_cap_names_its_limit() -> None:
    too_many = [{"q": [0.0] * ARM.dof}] * (MAX_WAYPOINTS + 1)
    with pytest.raises(InvalidRequest) as exc:
        request.build(ARM, too_many)
    assert exc.value.pointer == "/waypoints"
    assert exc.value.values["limit"] == MAX_WAYPOINTS >= 10_000
