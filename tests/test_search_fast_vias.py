"""Free via velocities passed fast near a position limit (NOTES' known gap, issue
15): a joint leaves a waypoint close to a limit with a given velocity away from
it, and the next via (free velocity) lies a little further on. The braking
window (came from rest inside the limits) allowed only slow velocities there;
the search's window is widened by forward propagation from the given velocity
(``freevia.grid.reached``). Seeded random cases against a closed form (one
joint moving, the via on its fastest monotone path: the 2-point minimum time),
against IPOPT (multi-start, warm-started from the switching plan) and the
independent verifier; a failure prints its waypoints."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from dynamics import robots
from planners import optimal, request, switching
from planners.checks.verify import verify

PUMA = robots.get("puma560")


def fast_near_limit(seed: int) -> list[dict[str, Any]]:
    """3-4 waypoints: joint j starts 0.02-0.1 rad inside a limit moving away from
    it at 30-70 % of its velocity bound; the first via (free velocity) lies
    0.05-0.15 rad further, the next (if any) 0.1-0.4, the goal at rest 0.4-1 rad
    beyond; the other joints move a little (0.1 rad at most), from rest."""
    rng = np.random.default_rng(7000 + seed)
    n, j = PUMA.dof, int(rng.integers(PUMA.dof))
    side = 1.0 if rng.random() < 0.5 else -1.0
    limit = PUMA.max_position[j] if side > 0 else PUMA.min_position[j]
    count = int(rng.integers(3, 5))
    mid = 0.5 * (PUMA.min_position + PUMA.max_position)
    q = mid + rng.uniform(-0.05, 0.05, (count, n))
    steps = [rng.uniform(0.05, 0.15), rng.uniform(0.1, 0.4)][:count - 2]
    q[0, j] = limit - side * rng.uniform(0.02, 0.1)
    for w, step in enumerate([*steps, rng.uniform(0.4, 1.0)], start=1):
        q[w, j] = q[w - 1, j] - side * step
    v0 = np.zeros(n)
    v0[j] = -side * rng.uniform(0.3, 0.7) * PUMA.max_velocity[j]
    wps: list[dict[str, Any]] = [{"q": x.tolist()} for x in q]
    wps[0]["qd"], wps[-1]["qd"] = v0.tolist(), [0.0] * n
    return wps


@pytest.mark.parametrize("seed", range(12))
def test_fast_via_near_a_limit_is_near_ipopt(seed: int) -> None:
    wps = fast_near_limit(seed)
    prob = request.build(PUMA, wps)
    plan = switching.plan(prob)
    case = json.dumps({"robot": "puma560", "waypoints": wps})
    assert plan.ok and verify(plan, prob).ok, case
    opt = optimal.plan(prob, warm_start=plan, time_limit=120.0, extra_starts=2)
    assert opt.ok, (opt.reason, case)
    assert plan.duration <= 1.005 * opt.duration, (plan.duration, opt.duration, case)


def _rest_to(x0: float, s0: float, d: float, vmax: float, up: float, down: float) -> float:
    """Minimum time (s) to cover distance d > 0 starting at speed s0 >= 0 in that
    direction and ending at rest: speed up at ``up``, coast at vmax if reached,
    brake at ``down`` (needs s0² <= 2 down d)."""
    peak = min(vmax, np.sqrt((2.0 * up * down * d + down * s0 * s0) / (up + down)))
    ramps = (peak * peak - s0 * s0) / (2.0 * up) + peak * peak / (2.0 * down)
    return float((peak - s0) / up + peak / down + (d - ramps) / peak)


@pytest.mark.parametrize("seed", range(8))
def test_fast_via_on_the_fastest_path_against_closed_form(seed: int) -> None:
    """One joint leaves 0.01-0.1 rad inside a limit at 30-80 % of its velocity
    bound away from it, passes a free-velocity via 5-40 % of the way and stops
    0.5-1.5 rad away; the others stay. The via lies on the joint's fastest
    monotone path, so the optimum is the 2-point minimum time (the braking window
    alone gave up to 7 % more: the NOTES example 0.4271 s for 0.4 s)."""
    rng = np.random.default_rng(8000 + seed)
    j = int(rng.integers(PUMA.dof))
    side = 1.0 if rng.random() < 0.5 else -1.0
    limit = PUMA.max_position[j] if side > 0 else PUMA.min_position[j]
    vmax, amax = PUMA.max_velocity[j], PUMA.max_acceleration[j]
    s0 = rng.uniform(0.3, 0.8) * vmax
    d = max(rng.uniform(0.5, 1.5), 1.2 * s0 * s0 / (2.0 * amax))
    x0 = limit - side * rng.uniform(0.01, 0.1)
    q = np.zeros((3, PUMA.dof))
    q[:, j] = x0, x0 - side * rng.uniform(0.05, 0.4) * d, x0 - side * d
    v0 = np.zeros(PUMA.dof)
    v0[j] = -side * s0
    wps: list[dict[str, Any]] = [{"q": x.tolist()} for x in q]
    wps[0]["qd"], wps[-1]["qd"] = v0.tolist(), [0.0] * PUMA.dof
    prob = request.build(PUMA, wps)
    plan = switching.plan(prob)
    case = json.dumps({"robot": "puma560", "waypoints": wps})
    assert plan.ok and verify(plan, prob).ok, case
    lim = prob.limits
    up = -lim.min_acceleration[j] if side > 0 else lim.max_acceleration[j]
    down = lim.max_acceleration[j] if side > 0 else -lim.min_acceleration[j]
    best = _rest_to(x0, s0, d, vmax, up, down)
    assert best * (1 - 1e-9) <= plan.duration <= best * (1 + 1e-3), (plan.duration, best, case)
