"""Issue 15 item 5: free vias at the optimum. A fixed set of hard seeded 4-10-
waypoint problems (``benchmarks.bench_scale.free_via_problem``: free via
velocities, and about half the via positions free too) on four arms, against the
best known durations: multi-start IPOPT (``optimal``, 3 starts, warm-started from
the switching plan of the time), measured by ``benchmarks/bench_scale.py`` on
2026-12-23 (18:55 UTC) and kept here as numbers: the switching plan must be
within 0.5 % of each."""

from __future__ import annotations

import pytest

from benchmarks.bench_scale import free_via_problem
from dynamics import robots
from planners import switching
from planners.checks.verify import verify

#: (robot, seed, free positions, IPOPT's duration s): the eight worst of 48.
HARD = [("stanford", 0, True, 6.920612277235928), ("puma560", 1, False, 6.184386228603039),
        ("puma560", 0, True, 6.397977002371778), ("stanford", 1, False, 6.999749238496241),
        ("puma560", 0, False, 10.777085247958357), ("puma560", 3, False, 12.13957278115679),
        ("puma560", 1, True, 4.0122306783211545), ("ur5", 0, True, 11.59374340653241)]


@pytest.mark.parametrize(("robot", "seed", "free_positions", "ipopt"), HARD)
def test_hard_free_via_problems_within_half_a_percent_of_ipopt(
        robot: str, seed: int, free_positions: bool, ipopt: float) -> None:
    prob = free_via_problem(robots.get(robot), seed, free_positions)
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    assert plan.duration <= 1.005 * ipopt, f"{robot} seed {seed}: {plan.duration / ipopt}"


def test_free_positions_are_searched_on_a_second_grid() -> None:
    """PUMA 560, bench_baselines' 5-waypoint free-position seed 3: on 9 candidates per
    via and joint the plan was 1.9 % above IPOPT (2.2517 s vs 2.2092 s), on 10 within
    0.04 %; with free positions both grids are searched and the shorter kept. IPOPT
    (two starts, one warm from the switching plan, which it may only improve) is solved
    here."""
    from benchmarks import bench_baselines as bb
    from planners import optimal
    from planners.problem import Limits

    arm = robots.get("puma560")
    prob = bb._problem(arm, Limits.from_arm(arm), 3, 5, free_positions=True)
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    best = optimal.plan(prob, warm_start=plan, time_limit=120.0, extra_starts=1)
    assert best.ok, best.reason
    assert best.duration <= plan.duration * (1 + 1e-6)
    assert plan.duration <= 1.005 * best.duration, (plan.duration, best.duration)
